#include "mission/file_journal.h"

namespace ipas::mission {

void FileJournal::Load(const JournalHeader& h) {
  contents_ = ActorJournalFile::Read(dir_, h, &state_);
  loaded_ = true;
}

void FileJournal::Create(const JournalHeader& h) {
  file_ = std::make_unique<ActorJournalFile>(ActorJournalFile::Create(dir_, h));
}

JournalContents FileJournal::Read(const JournalHeader& h, ActorCheckpoint* state) {
  if (!loaded_) Load(h);
  *state = state_;
  return contents_;
}

void FileJournal::Reopen() { file_ = std::make_unique<ActorJournalFile>(ActorJournalFile::Open(dir_)); }

}  // namespace ipas::mission

// The actor's checkpoint files (ipas/actor_journal.h: journal.jsonl and state.json in a
// directory) as the role's journal port, as the distributed actor keeps them. The journal is read
// once (Load, before the process makes its participant: it says which restart this is); Read()
// gives that reading. Files only, no DDS.
#pragma once

#include <memory>
#include <string>

#include "ipas/actor_journal.h"
#include "mission/ports.h"

namespace ipas::mission {

class FileJournal final : public JournalPort {
 public:
  explicit FileJournal(std::string dir) : dir_(std::move(dir)) {}
  // Reads the journal and state (throws std::runtime_error on a bad journal).
  void Load(const JournalHeader& h);
  const JournalContents& contents() const { return contents_; }
  void Create(const JournalHeader& h) override;
  JournalContents Read(const JournalHeader& h, ActorCheckpoint* state) override;
  void Reopen() override;
  void AppendTick(const JournalTick& t) override { file_->AppendTick(t); }
  void AppendFault(const JournalFault& f) override { file_->AppendFault(f); }
  void WriteState(const ActorCheckpoint& c) override { file_->WriteState(c); }

 private:
  std::string dir_;
  bool loaded_ = false;
  JournalContents contents_;
  ActorCheckpoint state_;
  std::unique_ptr<ActorJournalFile> file_;
};

}  // namespace ipas::mission

// The actor's journal files (journal.jsonl and state.json under runs/<id>/checkpoint/): what is
// written is read back bit for bit, a torn last line is ignored and cut off, a corrupt line is
// refused with its line number, and a journal of another mission is refused.
#include "actor_journal_support.h"

namespace ipas {
namespace {

namespace fs = std::filesystem;
using namespace test_support;

void ExpectSameReport(const SensorReport& a, const SensorReport& b, const std::string& where) {
  EXPECT_EQ(a.sensor_id, b.sensor_id) << where;
  EXPECT_EQ(a.seq, b.seq) << where;
  EXPECT_EQ(a.tick, b.tick) << where;
  EXPECT_EQ(a.state, b.state) << where;
  EXPECT_EQ(a.vertex, b.vertex) << where;
  EXPECT_EQ(a.assigned_basis, b.assigned_basis) << where;
  EXPECT_EQ(a.has_measurement, b.has_measurement) << where;
  EXPECT_EQ(Bits(a.z), Bits(b.z)) << where << ": z " << a.z << " vs " << b.z;
}

void ExpectSameTick(const JournalTick& a, const JournalTick& b) {
  const std::string w = "tick " + std::to_string(a.tick);
  EXPECT_EQ(a.tick, b.tick);
  EXPECT_EQ(a.digest, b.digest) << w;
  ASSERT_EQ(a.changes.size(), b.changes.size()) << w;
  for (std::size_t i = 0; i < a.changes.size(); ++i) {
    EXPECT_EQ(a.changes[i].sensor_id, b.changes[i].sensor_id) << w;
    EXPECT_EQ(a.changes[i].alive, b.changes[i].alive) << w;
    EXPECT_EQ(a.changes[i].reason, b.changes[i].reason) << w;
  }
  ASSERT_EQ(a.reports.size(), b.reports.size()) << w;
  for (std::size_t i = 0; i < a.reports.size(); ++i)
    ExpectSameReport(a.reports[i], b.reports[i], w + " report " + std::to_string(i));
}

void WriteAll(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f << text;
}
std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  std::string l;
  while (std::getline(in, l)) out.push_back(l);
  return out;
}
std::string Join(const std::vector<std::string>& lines) {
  std::string s;
  for (const std::string& l : lines) s += l + "\n";
  return s;
}

JournalHeader Header() {
  JournalHeader h;
  h.scenario = "ipast_illustrative";
  h.seed = 0x8000000000000005ULL;  // beyond int64
  h.n_s = 3;
  h.n_p = 9;
  h.final_tick = 800;
  return h;
}

std::vector<JournalTick> SampleTicks() {
  std::vector<JournalTick> ticks;
  const double zs[] = {0.1 + 0.2, 1e-300, 5e-324, -1.7976931348623157e308, 1.0 / 3.0, 4.0};
  for (int t = 0; t < 4; ++t) {
    JournalTick j;
    j.tick = t;
    for (int id = 0; id < 3; ++id) {
      if (t >= 2 && id == 2) continue;  // sensor 2 lost at tick 2
      SensorReport r = MakeReport(id, t, t);
      r.vertex = 20 * id + t;
      r.assigned_basis = id == 1 ? -1 : id + 3;
      r.state = t == 1 ? SensorState::kMoving : SensorState::kMeasuring;
      r.has_measurement = t != 1;
      r.z = r.has_measurement ? zs[(t + id) % 6] : 0.0;
      j.reports.push_back(r);
    }
    if (t == 2) j.changes.push_back({2, false, kNoReport});
    if (t == 3) j.changes.push_back({0, true, "a \"current\" report\nagain, \xc3\xa9"});
    j.digest = t == 0 ? 0 : (t == 1 ? ~0ULL : 0x0123456789abcdefULL * static_cast<unsigned>(t));
    ticks.push_back(j);
  }
  return ticks;
}

TEST(ActorJournalFile, WhatIsWrittenIsReadBackBitForBit) {
  TempDir tmp;
  const std::string dir = tmp.path() + "/nested/checkpoint";  // Create makes the directories
  ActorJournalFile jf = ActorJournalFile::Create(dir, Header());
  EXPECT_EQ(jf.dir(), dir);
  const std::vector<JournalTick> ticks = SampleTicks();
  jf.AppendTick(ticks[0]);
  jf.AppendTick(ticks[1]);
  jf.AppendFault({2, "kill"});
  jf.AppendTick(ticks[2]);
  jf.AppendTick(ticks[3]);
  jf.AppendFault({4, "stop"});
  const ActorCheckpoint state = AwkwardCheckpoint();
  jf.WriteState(AwkwardCheckpoint());
  EXPECT_FALSE(fs::exists(dir + "/state.json.tmp"));
  // One header, one line per tick or fault, each a complete line.
  const std::string raw = ReadAll(dir + "/journal.jsonl");
  EXPECT_EQ(Lines(raw).size(), 7u);
  EXPECT_EQ(raw.back(), '\n');

  ActorCheckpoint got;
  const JournalContents c = ActorJournalFile::Read(dir, Header(), &got);
  EXPECT_FALSE(c.torn_tail);
  EXPECT_EQ(c.header.scenario, "ipast_illustrative");
  EXPECT_EQ(c.header.seed, 0x8000000000000005ULL);
  EXPECT_EQ(c.header.n_s, 3);
  EXPECT_EQ(c.header.n_p, 9);
  EXPECT_EQ(c.header.final_tick, 800);
  ASSERT_EQ(c.ticks.size(), ticks.size());
  for (std::size_t i = 0; i < ticks.size(); ++i) ExpectSameTick(ticks[i], c.ticks[i]);
  ASSERT_EQ(c.faults.size(), 2u);
  EXPECT_EQ(c.faults[0].tick, 2);
  EXPECT_EQ(c.faults[0].kind, "kill");
  EXPECT_EQ(c.faults[1].tick, 4);
  EXPECT_EQ(c.faults[1].kind, "stop");
  ExpectSameCheckpoint(state, got);
  // The journal alone, without its state.
  EXPECT_EQ(ActorJournalFile::Read(dir, Header(), nullptr).ticks.size(), 4u);

  // A later state replaces the earlier one.
  ActorCheckpoint later = state;
  later.tick = 322;
  ActorJournalFile::Open(dir).WriteState(later);
  ActorJournalFile::Read(dir, Header(), &got);
  EXPECT_EQ(got.tick, 322);

  // Create again: a new, empty journal, and no state; with no tick journaled there is no state
  // to read (an actor that died in its first tick starts afresh).
  ActorJournalFile fresh = ActorJournalFile::Create(dir, Header());
  EXPECT_FALSE(fs::exists(dir + "/state.json"));
  ActorCheckpoint untouched;
  untouched.tick = 99;
  EXPECT_TRUE(ActorJournalFile::Read(dir, Header(), &untouched).ticks.empty());
  EXPECT_EQ(untouched.tick, 99);
  // One journaled tick without its state: the actor died between the two writes of tick 0,
  // so there is no state yet (tick -1).
  fresh.AppendTick(ticks[0]);
  got.tick = 5;
  EXPECT_EQ(ActorJournalFile::Read(dir, Header(), &got).ticks.size(), 1u);
  EXPECT_EQ(got.tick, -1);
  // Two journaled ticks without a state are refused: a state was written after the first.
  fresh.AppendTick(ticks[1]);
  const std::string no_state = ErrorOf([&] { ActorJournalFile::Read(dir, Header(), &got); });
  EXPECT_NE(no_state.find("no actor state"), std::string::npos) << no_state;
  // A state file that was edited is refused, naming the file.
  fresh.WriteState(state);
  {
    nlohmann::json j = nlohmann::json::parse(ReadAll(dir + "/state.json"));
    j["covariance"][0][0] = 0.5;
    WriteAll(dir + "/state.json", j.dump() + "\n");
  }
  const std::string edited = ErrorOf([&] { ActorJournalFile::Read(dir, Header(), &got); });
  EXPECT_NE(edited.find("state.json: its digest does not match its contents"), std::string::npos)
      << edited;
}

TEST(ActorJournalFile, ATornLastLineIsIgnoredAndCutOffBeforeAppending) {
  TempDir tmp;
  const std::string dir = tmp.path();
  const std::vector<JournalTick> ticks = SampleTicks();
  ActorJournalFile jf = ActorJournalFile::Create(dir, Header());
  jf.AppendTick(ticks[0]);
  jf.AppendTick(ticks[1]);
  const std::string path = dir + "/journal.jsonl";
  const std::string whole = ReadAll(path);
  // Open on an intact journal cuts nothing.
  ActorJournalFile::Open(dir);
  EXPECT_EQ(ReadAll(path), whole);
  // The actor died half-way through tick 2's line.
  {
    std::ofstream f(path, std::ios::app | std::ios::binary);
    f << R"({"type":"tick","tick":2,"changes":[],"reports":[[0,2,2,2,2,3,tr)";
  }
  JournalContents c = ActorJournalFile::Read(dir, Header(), nullptr);
  EXPECT_TRUE(c.torn_tail);
  ASSERT_EQ(c.ticks.size(), 2u);
  ExpectSameTick(ticks[1], c.ticks[1]);
  // Even a torn line that happens to parse is not taken: it has no newline.
  WriteAll(path, whole + R"({"type":"fault","tick":9,"kind":"kill"})");
  c = ActorJournalFile::Read(dir, Header(), nullptr);
  EXPECT_TRUE(c.torn_tail);
  EXPECT_TRUE(c.faults.empty());

  // The restarted actor appends after cutting the torn line off.
  ActorJournalFile again = ActorJournalFile::Open(dir);
  EXPECT_EQ(ReadAll(path), whole);
  again.AppendTick(ticks[2]);
  c = ActorJournalFile::Read(dir, Header(), nullptr);
  EXPECT_FALSE(c.torn_tail);
  ASSERT_EQ(c.ticks.size(), 3u);
  ExpectSameTick(ticks[2], c.ticks[2]);
  EXPECT_TRUE(c.faults.empty());
}

TEST(ActorJournalFile, ACorruptLineIsRefusedWithItsLineNumber) {
  TempDir tmp;
  const std::string dir = tmp.path();
  const std::vector<JournalTick> ticks = SampleTicks();
  ActorJournalFile jf = ActorJournalFile::Create(dir, Header());
  for (const JournalTick& t : ticks) jf.AppendTick(t);
  const std::string path = dir + "/journal.jsonl";
  const std::vector<std::string> good = Lines(ReadAll(path));
  ASSERT_EQ(good.size(), 5u);
  struct Case {
    std::size_t line;  // 0-based
    std::string text;
  };
  const Case cases[] = {
      {2, "this is not json"},
      {2, good[2].substr(0, good[2].size() / 2)},  // a cut line in the middle (not the last)
      {1, R"({"type":"tick","tick":0,"changes":[],"reports":[],"digest":"xyz"})"},
      {3, R"({"type":"tick","tick":2,"changes":[],"reports":[[0,2,2,9,0,0,false,0.0]],"digest":"0000000000000000"})"},
      {3, R"({"type":"tick","tick":2,"changes":[],"digest":"0000000000000000"})"},
      {2, R"({"type":"plan","tick":1})"},
      {4, "garbage"},  // the last line, but complete (with its newline): corrupt, not torn
      {0, good[1]},    // the first line is not the header
  };
  for (const Case& k : cases) {
    std::vector<std::string> lines = good;
    lines[k.line] = k.text;
    WriteAll(path, Join(lines));
    const std::string e = ErrorOf([&] { ActorJournalFile::Read(dir, Header(), nullptr); });
    const std::string where = "journal.jsonl:" + std::to_string(k.line + 1) + ": ";
    EXPECT_NE(e.find(where), std::string::npos) << k.text << " -> " << e;
  }
  // An empty journal has no header.
  WriteAll(path, "");
  EXPECT_NE(ErrorOf([&] { ActorJournalFile::Read(dir, Header(), nullptr); }).find("no header line"),
            std::string::npos);
  // No journal at all.
  fs::remove(path);
  EXPECT_NE(ErrorOf([&] { ActorJournalFile::Read(dir, Header(), nullptr); }).find("no actor journal"),
            std::string::npos);
  EXPECT_THROW(ActorJournalFile::Open(dir), std::runtime_error);
}

TEST(ActorJournalFile, AJournalOfAnotherMissionIsRefused) {
  TempDir tmp;
  const std::string dir = tmp.path();
  ActorJournalFile::Create(dir, Header()).AppendTick(SampleTicks()[0]);
  ASSERT_NO_THROW(ActorJournalFile::Read(dir, Header(), nullptr));
  using Edit = void (*)(JournalHeader&);
  const Edit edits[] = {
      [](JournalHeader& h) { h.seed += 1; },
      [](JournalHeader& h) { h.scenario = "ipast_doors"; },
      [](JournalHeader& h) { h.n_s = 2; },
      [](JournalHeader& h) { h.n_p = 36; },
      [](JournalHeader& h) { h.final_tick = 801; },
  };
  for (Edit edit : edits) {
    JournalHeader other = Header();
    edit(other);
    const std::string e = ErrorOf([&] { ActorJournalFile::Read(dir, other, nullptr); });
    EXPECT_NE(e.find("journal.jsonl:1: the journal is of another mission"), std::string::npos) << e;
  }
}

}  // namespace
}  // namespace ipas

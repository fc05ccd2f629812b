// The actor's checkpoint survives the host, not only the process: every journal line is on the
// disk (fdatasync or fsync of the journal) before AppendTick returns, the state file is synced
// before it is renamed into place and its directory after, and a new journal's directory is
// synced; a resumed actor publishes a tick only once the tick's line is synced. This executable
// defines fsync and fdatasync itself, so every call the code under test makes is seen (and then
// made, through the system call).
#include <sys/syscall.h>
#include <unistd.h>

#include <mutex>

#include "actor_journal_support.h"
#include "mission/actor_role.h"
#include "mission/file_journal.h"
#include "../mission/scripted_ports.h"

namespace {

struct SyncCall {
  std::string path;  // what the descriptor names
  bool data_only;    // fdatasync
};
std::mutex g_mutex;
std::vector<SyncCall> g_calls;

void Note(int fd, bool data_only) {
  char buf[4096];
  const std::string link = "/proc/self/fd/" + std::to_string(fd);
  const ssize_t n = readlink(link.c_str(), buf, sizeof buf - 1);
  std::lock_guard<std::mutex> lock(g_mutex);
  g_calls.push_back({n > 0 ? std::string(buf, static_cast<std::size_t>(n)) : "?", data_only});
}

}  // namespace

extern "C" int fsync(int fd) {
  Note(fd, false);
  return static_cast<int>(syscall(SYS_fsync, fd));
}
extern "C" int fdatasync(int fd) {
  Note(fd, true);
  return static_cast<int>(syscall(SYS_fdatasync, fd));
}

namespace ipas {
namespace {

using namespace test_support;

std::vector<SyncCall> TakeCalls() {
  std::lock_guard<std::mutex> lock(g_mutex);
  std::vector<SyncCall> c;
  c.swap(g_calls);
  return c;
}
// How many of `calls` synced `path` (fsync only, when full).
int Synced(const std::vector<SyncCall>& calls, const std::string& path, bool full = false) {
  int n = 0;
  for (const SyncCall& c : calls) n += c.path == path && (!full || !c.data_only) ? 1 : 0;
  return n;
}
std::string Describe(const std::vector<SyncCall>& calls) {
  std::string s;
  for (const SyncCall& c : calls) s += (c.data_only ? " fdatasync " : " fsync ") + c.path;
  return s.empty() ? " (none)" : s;
}

JournalHeader Header() {
  JournalHeader h;
  h.scenario = "s";
  h.seed = 1;
  h.n_s = 3;
  h.n_p = 9;
  h.final_tick = 10;
  return h;
}

TEST(ActorJournalSync, EveryLineAndEveryStateIsOnTheDiskBeforeTheCallReturns) {
  TempDir tmp;
  const std::string dir = fs::weakly_canonical(tmp.path() + "/checkpoint").string();
  const std::string journal = dir + "/journal.jsonl", state = dir + "/state.json";
  TakeCalls();
  ActorJournalFile jf = ActorJournalFile::Create(dir, Header());
  std::vector<SyncCall> c = TakeCalls();
  // The header, then the directory that now holds the journal.
  EXPECT_GE(Synced(c, journal + ".tmp", true) + Synced(c, journal, true), 1) << Describe(c);
  EXPECT_GE(Synced(c, dir, true), 1) << Describe(c);

  for (int t = 0; t < 3; ++t) {
    JournalTick tick;
    tick.tick = t;
    tick.reports.push_back(MakeReport(0, t, t));
    jf.AppendTick(tick);
    c = TakeCalls();
    EXPECT_EQ(Synced(c, journal), 1) << "tick " << t << ":" << Describe(c);
  }
  jf.AppendFault({3, "kill"});
  c = TakeCalls();
  EXPECT_EQ(Synced(c, journal), 1) << Describe(c);

  jf.WriteState(AwkwardCheckpoint());
  c = TakeCalls();
  // The new state's bytes before the rename, the rename after it.
  ASSERT_EQ(c.size(), 2u) << Describe(c);
  EXPECT_EQ(c[0].path, state + ".tmp");
  EXPECT_FALSE(c[0].data_only);
  EXPECT_EQ(c[1].path, dir);

  // A torn last line is cut off durably before the restarted actor appends.
  {
    std::ofstream f(journal, std::ios::app | std::ios::binary);
    f << R"({"type":"tick","tick":4,"cha)";
  }
  ActorJournalFile::Open(dir);
  c = TakeCalls();
  EXPECT_GE(Synced(c, journal), 1) << Describe(c);
}

// The actor's role over the files (as the distributed actor runs): a tick's tick-done is
// published only after the tick's journal line was synced.
class OrderedPorts final : public mission::ActorPorts {
 public:
  explicit OrderedPorts(mission::JournalPort* j, std::string journal)
      : journal_(j), path_(std::move(journal)) {}
  test_support::ScriptedActor inner;
  std::vector<std::string> problems;
  int published = 0;

  void Info(const std::string& l) override { inner.Info(l); }
  void Warn(const std::string& l) override { inner.Warn(l); }
  void Strike(const SensorFault& f) override { inner.Strike(f); }
  std::optional<mission::FromWriter<SensorReport>> TakeReport() override { return inner.TakeReport(); }
  std::optional<mission::ClockTick> TakeClock() override { return std::nullopt; }
  bool WriterLapsed(long w) override { return inner.WriterLapsed(w); }
  bool PublishPlan(const PlanRecord& p) override { return inner.PublishPlan(p); }
  bool PublishTickDone(const mission::TickDone& d) override {
    // The tick's line is in the file and a sync of the journal came after the line was written.
    const std::vector<SyncCall> c = TakeCalls();
    const std::string text = ReadAll(path_);
    const std::string line = "\"tick\":" + std::to_string(d.tick) + ",";
    if (text.find(line) == std::string::npos)
      problems.push_back("tick " + std::to_string(d.tick) + " published before it was journaled");
    if (Synced(c, path_) == 0)
      problems.push_back("tick " + std::to_string(d.tick) + " published before its line was synced");
    ++published;
    return inner.PublishTickDone(d);
  }
  mission::ConsensusPort* Consensus() override { return nullptr; }
  mission::JournalPort* Journal() override { return journal_; }
  bool Rejoin(int, bool) override { return true; }

 private:
  mission::JournalPort* journal_;
  std::string path_;
};

TEST(ActorJournalSync, ATickLeavesOnlyOnceItsLineIsOnTheDisk) {
  TempDir tmp;
  const std::string dir = fs::weakly_canonical(tmp.path()).string();
  mission::MissionSetup m = test_support::MissionOf("ipast_illustrative.yaml");
  FieldNode field(*m.problem, m.dynamics, m.theta0, m.seed);
  std::vector<SensorNode> sensors = m.Sensors();
  mission::FileJournal files(dir);
  OrderedPorts ports(&files, dir + "/journal.jsonl");
  mission::ActorRole actor(m, ports, mission::ActorRoleOptions{});
  TakeCalls();
  constexpr int kTicks = 30;
  std::size_t applied = 0;
  for (int k = 0; k < kTicks; ++k) {
    for (SensorNode& s : sensors)
      ports.inner.reports.push_back(
          {s.Report(k, s.Measures(k) ? field.TrueThreat(s.vertex()) : 0.0), s.id()});
    for (int step = 0; step < 100 && ports.published == k; ++step) actor.Advance();
    ASSERT_EQ(ports.published, k + 1) << "tick " << k << " did not complete";
    for (; applied < ports.inner.done.size(); ++applied)
      for (const SensorCommand& c : ports.inner.done[applied].commands)
        sensors[static_cast<std::size_t>(c.sensor_id)].OnCommand(c);
    field.Advance();
  }
  EXPECT_TRUE(ports.problems.empty()) << ports.problems.front();
  EXPECT_TRUE(actor.failure().empty()) << actor.failure();
}

}  // namespace
}  // namespace ipas

// A resume from a journal whose end was torn (a power cut while a line was being written): the
// journal is cut at every byte offset within its last two lines, and the actor restarted on it
// over the files, as the distributed actor runs. Each time it either goes on from the last whole
// line, exactly as the uninterrupted actor did (its re-sent tick-done and its next one equal the
// clean run's), or refuses with the reason; it never crashes and never takes a torn line.
#include <gtest/gtest.h>

#include <memory>

#include "../ipas/actor_journal_support.h"
#include "mission/actor_role.h"
#include "mission/file_journal.h"
#include "scripted_ports.h"

namespace ipas {
namespace {

using mission::ActorRole;
using mission::Input;
using mission::Progress;
using test_support::ReadAll;
using test_support::ScriptedActor;
using test_support::TempDir;

void WriteAll(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f << text;
}

// The field simulator and the sensors, played for the actor; every report is kept, as the
// sensors' durable history keeps them for a restarted actor.
struct World {
  explicit World(const mission::MissionSetup& m)
      : field(*m.problem, m.dynamics, m.theta0, m.seed), sensors(m.Sensors()) {}
  void SendTick(int k, ScriptedActor* ports) {
    for (SensorNode& s : sensors) {
      history.push_back(s.Report(k, s.Measures(k) ? field.TrueThreat(s.vertex()) : 0.0));
      ports->reports.push_back({history.back(), s.id()});
    }
  }
  void Apply(const mission::TickDone& d) {
    for (const SensorCommand& c : d.commands) sensors[static_cast<std::size_t>(c.sensor_id)].OnCommand(c);
    field.Advance();
  }
  FieldNode field;
  std::vector<SensorNode> sensors;
  std::vector<SensorReport> history;
};

// Advances until the role waits for something or finishes.
Progress Settle(ActorRole& actor) {
  Progress p = actor.Advance();
  for (int i = 0; i < 1000 && !p.finished && p.wait.input == Input::kNone; ++i) p = actor.Advance();
  return p;
}

// The actor's mission for ticks 0..n-1 (its tick-dones), journaled to `journal` (null: none).
struct Run {
  std::vector<mission::TickDone> done;
  std::vector<SensorReport> history;
};
Run RunTicks(const mission::MissionSetup& m, int n, mission::JournalPort* journal) {
  World world(m);
  ScriptedActor ports;
  ports.files = journal;
  ActorRole actor(m, ports, mission::ActorRoleOptions{});
  for (int k = 0; k < n; ++k) {
    world.SendTick(k, &ports);
    Settle(actor);
    EXPECT_EQ(ports.done.size(), static_cast<std::size_t>(k + 1)) << "tick " << k;
    if (ports.done.size() != static_cast<std::size_t>(k + 1)) break;
    world.Apply(ports.done.back());
  }
  return {ports.done, world.history};
}

void ExpectSameTickDone(const mission::TickDone& want, const mission::TickDone& got,
                        const std::string& where) {
  EXPECT_EQ(want.tick, got.tick) << where;
  EXPECT_EQ(want.done, got.done) << where;
  EXPECT_EQ(want.n_plans, got.n_plans) << where;
  EXPECT_EQ(want.actor_vertex, got.actor_vertex) << where;
  test_support::ExpectSameCommands(want.commands, got.commands, where);
}

// The tick lines that end in their newline.
int WholeTickLines(const std::string& text) {
  int n = 0;
  std::size_t from = 0;
  for (std::size_t nl; (nl = text.find('\n', from)) != std::string::npos; from = nl + 1)
    n += text.substr(from, nl - from).find("\"type\":\"tick\"") != std::string::npos ? 1 : 0;
  return n;
}

// Cuts the journal of `n_ticks` ticks at every offset of its last two lines and resumes.
void CutAndResume(int n_ticks, int* resumed, int* refused) {
  const mission::MissionSetup m = test_support::MissionOf("ipast_illustrative.yaml");
  const Run clean = RunTicks(m, n_ticks + 1, nullptr);
  ASSERT_EQ(clean.done.size(), static_cast<std::size_t>(n_ticks + 1));
  TempDir tmp;
  const std::string dir = tmp.path(), journal = dir + "/journal.jsonl";
  {
    mission::FileJournal files(dir);
    RunTicks(m, n_ticks, &files);
  }
  const std::string whole = ReadAll(journal), state = ReadAll(dir + "/state.json");
  ASSERT_EQ(WholeTickLines(whole), n_ticks);
  const std::size_t last = whole.rfind('\n', whole.size() - 2);
  const std::size_t first = whole.rfind('\n', last - 1) + 1;  // the second-to-last line
  for (std::size_t cut = first; cut <= whole.size(); ++cut) {
    const std::string text = whole.substr(0, cut);
    const std::string where = "cut at byte " + std::to_string(cut) + " of " + std::to_string(whole.size());
    WriteAll(journal, text);
    WriteAll(dir + "/state.json", state);
    const int k = WholeTickLines(text);
    const bool torn = text.back() != '\n';
    mission::FileJournal files(dir);
    ScriptedActor ports;
    ports.files = &files;
    for (const SensorReport& r : clean.history)
      if (r.tick <= k) ports.reports.push_back({r, r.sensor_id});
    mission::ActorRoleOptions o;
    o.resume = true;
    o.checkpoint_where = dir;
    ActorRole actor(m, ports, o);
    Settle(actor);
    if (!actor.failure().empty()) {
      // Refused: only when the state file is of a tick the cut journal no longer holds.
      ++*refused;
      EXPECT_NE(actor.failure().find("cannot resume from " + dir + ": the state file is of tick"),
                std::string::npos) << where << ": " << actor.failure();
      EXPECT_TRUE(ports.done.empty()) << where;
      continue;
    }
    ++*resumed;
    EXPECT_TRUE(ports.log.Warned("resumed from the checkpoint of tick " + std::to_string(k - 1) +
                                 (torn ? " (a torn last line ignored)" : ":")))
        << where << ": " << (ports.log.warn.empty() ? "" : ports.log.warn.back());
    // Its last tick-done again, then tick k from the reports the sensors gave again.
    ASSERT_EQ(ports.done.size(), 2u) << where;
    ExpectSameTickDone(clean.done[static_cast<std::size_t>(k - 1)], ports.done[0], where);
    ExpectSameTickDone(clean.done[static_cast<std::size_t>(k)], ports.done[1], where);
    // The torn line is gone from the file: the restart and tick k follow the last whole line.
    const std::string after = ReadAll(journal);
    EXPECT_EQ(after.compare(0, text.rfind('\n') + 1, text, 0, text.rfind('\n') + 1), 0) << where;
    EXPECT_EQ(WholeTickLines(after), k + 1) << where;
    EXPECT_EQ(after.back(), '\n') << where;
  }
}

TEST(ActorTornJournal, ACutJournalResumesFromItsLastWholeLine) {
  // 29 ticks journaled, the state file of tick 25: every cut leaves tick 26 or later whole.
  int resumed = 0, refused = 0;
  CutAndResume(29, &resumed, &refused);
  EXPECT_GT(resumed, 100);
  EXPECT_EQ(refused, 0);
}

TEST(ActorTornJournal, ACutBelowTheStateFileIsRefusedWithTheReason) {
  // 26 ticks journaled, the state file of the last (25): a cut that loses tick 25's line leaves a
  // state of a tick the journal does not hold, refused; only the whole journal resumes.
  int resumed = 0, refused = 0;
  CutAndResume(26, &resumed, &refused);
  EXPECT_EQ(resumed, 1);
  EXPECT_GT(refused, 100);
}

}  // namespace
}  // namespace ipas

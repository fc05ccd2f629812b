// Actor checkpoints and restart (docs/PROTOCOL.md, Faults and restarts).
//
// The actor is a deterministic function of what it is given: per tick, the membership changes
// and the reports (in canonical order). A checkpoint therefore has two parts:
// - the journal: one line per completed tick with exactly those inputs, and a digest of the
//   state the tick produced (iteration, flags, plans, the estimate and covariance, bit for bit);
// - the state: the actor's checkpoint proper after its last tick (estimate, covariance,
//   iteration, flags, the commands the tick issued, every sensor's last report sequence number),
//   rewritten atomically (the distributed actor: every 25 ticks and at the end, as a write costs
//   more than a lockstep tick), for people and for the restore's check.
// A restarted actor rebuilds its node by replaying the journal through the same node code
// (ReplayJournal): plans, reconfiguration history and the Appendix C book-keeping come back as
// they were, every tick's digest is checked on the way, and the state file is checked against
// the replay (bit for bit when it is of the last tick, by its journaled digest otherwise). It then resumes at the next tick; the ReportLedger it rebuilt refuses
// every report it had already taken, so no measurement is lost or applied twice.
//
// Pure: files and core structs only, no DDS. The in-process engine keeps the journal in memory
// and restores through the same replay when the scenario kills its actor.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include "ipas/ipast.h"
#include "ipas/validate.h"
#include "util/file_write.h"

namespace ipas {

struct MembershipChange {
  int sensor_id = 0;
  bool alive = false;  // false: SensorLost, true: SensorBack
  std::string reason;
};

// The actor's state after tick `tick`: what a restarted actor must have again.
struct ActorCheckpoint {
  int tick = -1;
  int l = 0;                     // IPAST iteration
  bool plan_final = false, plan_fail = false;
  int position = 0;              // the actor's vertex
  int n_plans = 0;
  int measurements_applied = 0;
  int dropped_reports = 0;
  Eigen::VectorXd theta;         // the estimate
  Eigen::MatrixXd covariance;
  std::vector<SensorCommand> commands;  // issued by the tick (its tick-done's), pending delivery
  bool done = false;
  std::vector<int> last_seq;     // ReportLedger: every sensor's last report taken
  std::vector<bool> alive;       // membership
};

ActorCheckpoint SnapshotActor(const ActorNode& actor, int tick, const ActorStep& step,
                              const ReportLedger& ledger);
// "" when a and b are equal bit for bit, else the first field that differs.
std::string CompareCheckpoints(const ActorCheckpoint& want, const ActorCheckpoint& got);
nlohmann::json CheckpointToJson(const ActorCheckpoint& c);
// Throws std::runtime_error on a malformed document.
ActorCheckpoint CheckpointFromJson(const nlohmann::json& j);
// FNV-1a over the bytes of the checkpoint's numbers (theta, covariance, iteration, flags, plans,
// position, commands, last seqs): equal digests mean, in practice, equal states.
std::uint64_t CheckpointDigest(const ActorCheckpoint& c);

// One completed tick: its inputs and the digest of the state after it.
struct JournalTick {
  int tick = 0;
  std::vector<MembershipChange> changes;  // applied before Tick, in this order
  std::vector<SensorReport> reports;      // Tick's reports, in the order given
  std::uint64_t digest = 0;               // CheckpointDigest after the tick
};

// An injected actor fault that already happened (a restarted actor does not repeat it).
struct JournalFault {
  int tick = 0;
  std::string kind;
};

// What identifies the mission a journal belongs to: a journal of another mission is refused.
struct JournalHeader {
  std::string scenario;
  std::uint64_t seed = 0;
  int n_s = 0, n_p = 0, final_tick = 0;
};

struct JournalContents {
  JournalHeader header;
  std::vector<JournalTick> ticks;
  std::vector<JournalFault> faults;
  bool torn_tail = false;  // the last line was cut short (the actor died writing it): ignored
};

// Replays `ticks` through a fresh `actor` (SensorLost / SensorBack, then Tick, as the engines
// call them), taking every report into `ledger`, and checks each tick's digest. after_tick(tick,
// step) runs after each tick (the engine's per-tick records). Returns "" or, when the replay
// does not reproduce the journal, where and why.
std::string ReplayJournal(const std::vector<JournalTick>& ticks, ActorNode* actor,
                          ReportLedger* ledger,
                          const std::function<void(const JournalTick&, const ActorStep&)>& after_tick,
                          ActorStep* last_step);

// The journal and state files of one actor, in a directory:
//   DIR/journal.jsonl  header line, then one line per completed tick or fault (appended)
//   DIR/state.json     the latest ActorCheckpoint (written to a temporary file, then renamed)
// Durable: each journal line is on the disk (fdatasync) before AppendTick/AppendFault returns,
// the state file is fsync'ed before its rename, and the directory after creating the journal and
// after each rename, so a checkpoint survives the death of the host, not only of the process.
// What a death (of either) can leave is a journal whose last line is cut short: Read() ignores a
// torn last line (one without its newline) and Open() cuts it off before appending. Every write
// is checked: a failure throws util::FileError naming the file and the reason.
class ActorJournalFile {
 public:
  // A new journal (an existing one is replaced). Throws std::runtime_error on I/O errors.
  static ActorJournalFile Create(const std::string& dir, const JournalHeader& header);
  // Reads DIR's journal and (when a tick was journaled) state; state->tick is -1 when the actor
  // died after journaling tick 0 and before writing its state. Throws std::runtime_error when
  // there is none, it is malformed before its last line, or its header is not `expect`'s.
  static JournalContents Read(const std::string& dir, const JournalHeader& expect,
                              ActorCheckpoint* state);
  // Appends to DIR's journal (after Read), cutting a torn last line off first.
  static ActorJournalFile Open(const std::string& dir);

  void AppendTick(const JournalTick& t);
  void AppendFault(const JournalFault& f);
  void WriteState(const ActorCheckpoint& c);
  const std::string& dir() const { return dir_; }

 private:
  explicit ActorJournalFile(std::string dir);
  void AppendLine(const std::string& line);
  std::string dir_;
  // The journal, open for appending.
  std::shared_ptr<util::AppendFile> file_;
};

}  // namespace ipas

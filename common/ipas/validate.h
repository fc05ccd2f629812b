// Validators for the core messages that come in from the network (docs/PROTOCOL.md, Sample
// validation): a sample that is malformed or out of range (NaN, unknown sensor id, stale or future
// tick, position off the grid, impossible basis or state, arrival before issue) is dropped and
// counted by the caller, never applied. Each validator returns the first reason the sample is
// refused, or kOk. Pure: core message structs only; no DDS (the processes convert wire samples
// first).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "ipas/ipast.h"

namespace ipas {

enum class Reject {
  kOk = 0,
  kUnknownSensor,       // sensor id outside [0, N_S)
  kWrongSensor,         // a valid id, but not the one this reader serves (truth for sensor k)
  kNegativeTick,        // a tick < 0
  kStaleTick,           // before the accepted window
  kFutureTick,          // after the accepted window
  kVertexOffGrid,       // a vertex outside [0, N_G)
  kNonFinite,           // NaN or infinity in a number
  kBadBasis,            // a basis index outside [-1, N_P)
  kBadState,            // an enum value outside its range
  kInconsistent,        // fields that contradict each other (measurement while not measuring, ...)
  kArriveBeforeIssued,  // a command whose arrive_tick < issued_tick
  kBadIndex,            // a plan index < 1 or an iteration counter < 0
  kEmptyPath,           // a plan whose path has no vertex although it claims a solution
  kPathTooLong,         // more vertices than the mission window could ever need
  kNotAdjacent,         // consecutive path vertices not 4-neighbours on the grid (nor equal)
  kNegativeVariance,    // a variance < 0
  kDuplicate,           // a report already applied (its sensor's sequence number, ReportLedger)
  kOldIncarnation,      // a report of a sensor process since restarted (ReportLedger)
};

// "ok", "unknown_sensor", ...: the reason's name for counters and the record.
const char* RejectName(Reject r);
// Every reason but kOk, in enum order (for counters).
const std::vector<Reject>& AllRejects();

// What the receiver knows: the mission's sizes and the ticks it accepts now.
struct ValidationLimits {
  int n_s = 0;           // sensors: ids in [0, n_s)
  int n_r = 0;           // grid side: vertices in [0, n_r * n_r)
  int n_p = 0;           // bases: assigned_basis in [-1, n_p)
  int min_tick = 0;      // accepted tick window [min_tick, max_tick]
  int max_tick = 0;
  int max_path = 0;      // longest plan path (vertices); 0: n_r * n_r * 4 + final tick
};

// The field simulator's truth sample as the sensor sees it (msg::TruthSample's fields).
struct TruthSampleView {
  int sensor_id = 0;
  int tick = 0;
  int vertex = 0;
  bool measure = false;
  double c = 0.0;
};

// A sensor's report (sensor -> actor): id in range, tick in the window, vertex on the grid, basis
// in [-1, N_P), state a SensorState, z finite, and a measurement only while measuring.
Reject ValidateReport(const SensorReport& r, const ValidationLimits& lim);
// A command (actor -> sensor): id in range, target a vertex or kStandDown, basis in [-1, N_P),
// ticks >= 0, issued in the window, arrive >= issued.
Reject ValidateCommand(const SensorCommand& c, const ValidationLimits& lim);
// A truth sample for sensor `own_id`: that id, tick in the window, vertex on the grid, c finite
// (and 0 when it is not to be measured).
Reject ValidateTruth(const TruthSampleView& t, int own_id, const ValidationLimits& lim);
// A plan (actor -> field, monitor): index >= 1, l >= 0, ready tick >= 0 and <= max_tick, a status
// in range, for an exact solution a non-empty path of grid vertices, each a neighbour of (or
// equal to) the one before, finite cost, variance >= 0 and finite, finite eps1.
Reject ValidatePlan(const PlanRecord& p, const ValidationLimits& lim);

// Counts of refused samples by reason (what the record lists as dropped_samples).
class RejectCounter {
 public:
  // Counts r (kOk is not counted); returns whether the sample is to be applied.
  bool Admit(Reject r);
  std::uint64_t count(Reject r) const { return counts_[static_cast<int>(r)]; }
  std::uint64_t total() const;
  // "unknown_sensor=2 non_finite=1" (only reasons seen), or "" when nothing was refused.
  std::string Summary() const;
  // Adds n refusals of reason r (a restarted sensor's predecessor's counts, from its checkpoint).
  void Add(Reject r, std::uint64_t n) { counts_[static_cast<int>(r)] += r == Reject::kOk ? 0 : n; }

 private:
  std::uint64_t counts_[static_cast<int>(Reject::kOldIncarnation) + 1] = {};
};

// Exactly-once delivery of reports to the actor: per sensor, the highest sequence number taken
// so far. A sensor numbers its reports 0, 1, 2, ... (SensorReport::seq) and sends them in order,
// so a report whose seq is not above its sensor's last one was taken before (a redelivery from
// the durable history to a restarted actor, a duplicate on the wire, a replay) and is refused.
class ReportLedger {
 public:
  explicit ReportLedger(int n_s = 0)
      : last_(static_cast<std::size_t>(n_s), -1), incarnation_(static_cast<std::size_t>(n_s), 0) {}
  // kUnknownSensor for an id outside [0, N_S), kOldIncarnation for a report of an incarnation
  // before the latest taken from its sensor, kDuplicate for a seq already taken, else kOk. A
  // restarted sensor continues its predecessor's sequence numbers (its checkpoint), so its
  // first report is taken unless the predecessor's copy of it was.
  Reject Check(const SensorReport& r) const;
  // Records r as taken (Check(r) must have been kOk); the first report of a later incarnation
  // is a restart (restarts()).
  void Take(const SensorReport& r);
  // The last seq taken from sensor id (-1: none yet).
  int last(int id) const { return last_.at(static_cast<std::size_t>(id)); }
  const std::vector<int>& last_seq() const { return last_; }
  // Every sensor's latest incarnation taken (0: never restarted).
  const std::vector<int>& incarnations() const { return incarnation_; }
  // The restarts seen, in the order their first reports were taken.
  const std::vector<SensorRestart>& restarts() const { return restarts_; }
  std::uint64_t taken() const { return taken_; }
  std::uint64_t measurements_taken() const { return measurements_; }  // taken with a measurement

 private:
  std::vector<int> last_, incarnation_;
  std::vector<SensorRestart> restarts_;
  std::uint64_t taken_ = 0, measurements_ = 0;
};

}  // namespace ipas

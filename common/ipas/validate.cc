#include "ipas/validate.h"

#include <cmath>
#include <cstdlib>

#include "util/check.h"

namespace ipas {

namespace {

bool OnGrid(int v, const ValidationLimits& lim) {
  return v >= 0 && static_cast<long long>(v) < static_cast<long long>(lim.n_r) * lim.n_r;
}

Reject TickIn(int tick, const ValidationLimits& lim) {
  if (tick < 0) return Reject::kNegativeTick;
  if (tick < lim.min_tick) return Reject::kStaleTick;
  if (tick > lim.max_tick) return Reject::kFutureTick;
  return Reject::kOk;
}

bool BasisOk(int b, const ValidationLimits& lim) { return b >= -1 && b < lim.n_p; }

// Neighbours on the 4-connected grid (Sec. 2.1), or the same vertex (a wait).
bool Adjacent(int a, int b, int n_r) {
  const int dr = std::abs(a / n_r - b / n_r), dc = std::abs(a % n_r - b % n_r);
  return dr + dc <= 1;
}

}  // namespace

const char* RejectName(Reject r) {
  switch (r) {
    case Reject::kOk: return "ok";
    case Reject::kUnknownSensor: return "unknown_sensor";
    case Reject::kWrongSensor: return "wrong_sensor";
    case Reject::kNegativeTick: return "negative_tick";
    case Reject::kStaleTick: return "stale_tick";
    case Reject::kFutureTick: return "future_tick";
    case Reject::kVertexOffGrid: return "vertex_off_grid";
    case Reject::kNonFinite: return "non_finite";
    case Reject::kBadBasis: return "bad_basis";
    case Reject::kBadState: return "bad_state";
    case Reject::kInconsistent: return "inconsistent";
    case Reject::kArriveBeforeIssued: return "arrive_before_issued";
    case Reject::kBadIndex: return "bad_index";
    case Reject::kEmptyPath: return "empty_path";
    case Reject::kPathTooLong: return "path_too_long";
    case Reject::kNotAdjacent: return "not_adjacent";
    case Reject::kNegativeVariance: return "negative_variance";
    case Reject::kDuplicate: return "duplicate";
    case Reject::kOldIncarnation: return "old_incarnation";
  }
  return "unknown";
}

const std::vector<Reject>& AllRejects() {
  static const std::vector<Reject> all = [] {
    std::vector<Reject> v;
    for (int i = 1; i <= static_cast<int>(Reject::kOldIncarnation); ++i)
      v.push_back(static_cast<Reject>(i));
    return v;
  }();
  return all;
}

Reject ValidateReport(const SensorReport& r, const ValidationLimits& lim) {
  if (r.sensor_id < 0 || r.sensor_id >= lim.n_s) return Reject::kUnknownSensor;
  if (r.seq < 0 || r.incarnation < 0) return Reject::kBadIndex;
  if (const Reject t = TickIn(r.tick, lim); t != Reject::kOk) return t;
  const int state = static_cast<int>(r.state);
  if (state < static_cast<int>(SensorState::kIdle) || state > static_cast<int>(SensorState::kFailed))
    return Reject::kBadState;
  if (!OnGrid(r.vertex, lim)) return Reject::kVertexOffGrid;
  if (!BasisOk(r.assigned_basis, lim)) return Reject::kBadBasis;
  if (!std::isfinite(r.z)) return Reject::kNonFinite;
  if (r.has_measurement && r.state != SensorState::kMeasuring) return Reject::kInconsistent;
  if (!r.has_measurement && r.z != 0.0) return Reject::kInconsistent;
  return Reject::kOk;
}

Reject ValidateCommand(const SensorCommand& c, const ValidationLimits& lim) {
  if (c.sensor_id < 0 || c.sensor_id >= lim.n_s) return Reject::kUnknownSensor;
  if (c.target_vertex != kStandDown && !OnGrid(c.target_vertex, lim)) return Reject::kVertexOffGrid;
  if (!BasisOk(c.assigned_basis, lim)) return Reject::kBadBasis;
  if (c.arrive_tick < 0) return Reject::kNegativeTick;
  if (const Reject t = TickIn(c.issued_tick, lim); t != Reject::kOk) return t;
  if (c.arrive_tick < c.issued_tick) return Reject::kArriveBeforeIssued;
  return Reject::kOk;
}

Reject ValidateTruth(const TruthSampleView& t, int own_id, const ValidationLimits& lim) {
  if (t.sensor_id < 0 || t.sensor_id >= lim.n_s) return Reject::kUnknownSensor;
  if (t.sensor_id != own_id) return Reject::kWrongSensor;
  if (const Reject k = TickIn(t.tick, lim); k != Reject::kOk) return k;
  if (!OnGrid(t.vertex, lim)) return Reject::kVertexOffGrid;
  if (!std::isfinite(t.c)) return Reject::kNonFinite;
  if (!t.measure && t.c != 0.0) return Reject::kInconsistent;
  return Reject::kOk;
}

Reject ValidatePlan(const PlanRecord& p, const ValidationLimits& lim) {
  if (p.index < 1 || p.l < 0) return Reject::kBadIndex;
  if (p.ready_tick < 0 || p.start_tick < 0) return Reject::kNegativeTick;
  if (p.ready_tick > lim.max_tick) return Reject::kFutureTick;
  const int status = static_cast<int>(p.status);
  if (status < static_cast<int>(planning::PlannerStatus::kExactSolution) ||
      status > static_cast<int>(planning::PlannerStatus::kNoPathInWindow))
    return Reject::kBadState;
  const long long cap = lim.max_path > 0
                            ? lim.max_path
                            : 4LL * lim.n_r * lim.n_r + static_cast<long long>(lim.max_tick) + 1;
  if (static_cast<long long>(p.vertices.size()) > cap) return Reject::kPathTooLong;
  if (p.status == planning::PlannerStatus::kExactSolution && p.vertices.empty())
    return Reject::kEmptyPath;
  for (std::size_t j = 0; j < p.vertices.size(); ++j) {
    if (!OnGrid(p.vertices[j], lim)) return Reject::kVertexOffGrid;
    if (j > 0 && !Adjacent(p.vertices[j - 1], p.vertices[j], lim.n_r)) return Reject::kNotAdjacent;
  }
  if (!std::isfinite(p.estimated_cost) || !std::isfinite(p.variance) || !std::isfinite(p.eps1))
    return Reject::kNonFinite;
  if (p.variance < 0.0) return Reject::kNegativeVariance;
  return Reject::kOk;
}

bool RejectCounter::Admit(Reject r) {
  if (r == Reject::kOk) return true;
  ++counts_[static_cast<int>(r)];
  return false;
}

std::uint64_t RejectCounter::total() const {
  std::uint64_t t = 0;
  for (Reject r : AllRejects()) t += count(r);
  return t;
}

std::string RejectCounter::Summary() const {
  std::string s;
  for (Reject r : AllRejects())
    if (count(r) > 0)
      s += (s.empty() ? "" : " ") + std::string(RejectName(r)) + "=" + std::to_string(count(r));
  return s;
}

Reject ReportLedger::Check(const SensorReport& r) const {
  if (r.sensor_id < 0 || r.sensor_id >= static_cast<int>(last_.size())) return Reject::kUnknownSensor;
  const auto i = static_cast<std::size_t>(r.sensor_id);
  if (r.incarnation < incarnation_[i]) return Reject::kOldIncarnation;
  return r.seq > last_[i] ? Reject::kOk : Reject::kDuplicate;
}

void ReportLedger::Take(const SensorReport& r) {
  IPAS_DEMAND(Check(r) == Reject::kOk);
  const auto i = static_cast<std::size_t>(r.sensor_id);
  if (r.incarnation > incarnation_[i]) {
    incarnation_[i] = r.incarnation;
    restarts_.push_back({r.sensor_id, r.tick, r.incarnation});
  }
  last_[i] = r.seq;
  ++taken_;
  measurements_ += r.has_measurement ? 1 : 0;
}

}  // namespace ipas

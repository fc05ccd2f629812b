#include "mission/inbound.h"

#include <algorithm>
#include <cmath>

namespace ipas::mission {

Inbound::Inbound(const MissionSetup& m) {
  lim_.n_s = m.n_s;
  lim_.n_r = m.problem->grid.n_r();
  lim_.n_p = m.problem->basis.size();
  lim_.min_tick = 0;
  lim_.max_tick = m.final_tick;
  is_static_ = m.is_static;
  dt_kf_ = m.ipast.dt_kf;
}

Reject Inbound::Clock(const ClockTick& c) const {
  if (c.tick < 0) return Reject::kNegativeTick;
  if (c.tick > lim_.max_tick) return Reject::kFutureTick;
  if (!std::isfinite(c.time_s)) return Reject::kNonFinite;
  const double want = is_static_ ? 0.0 : c.tick * dt_kf_;
  if (std::abs(c.time_s - want) > 1e-9 * std::max(1.0, std::abs(want))) return Reject::kInconsistent;
  return Reject::kOk;
}

ValidationLimits Inbound::Window(int lo, int hi) const {
  ValidationLimits l = lim_;
  l.min_tick = lo;
  l.max_tick = hi;
  return l;
}

Reject Inbound::TickDone(const mission::TickDone& d, int tick) const {
  if (d.tick < 0) return Reject::kNegativeTick;
  if (d.tick < tick) return Reject::kStaleTick;
  if (d.tick > tick) return Reject::kFutureTick;
  if (d.n_plans < 0) return Reject::kBadIndex;
  int last = -1;
  for (const SensorCommand& c : d.commands) {
    if (const Reject r = ValidateCommand(c, Window(tick, tick)); r != Reject::kOk) return r;
    if (c.sensor_id <= last) return Reject::kInconsistent;
    last = c.sensor_id;
  }
  last = -1;
  for (int id : d.dropped) {
    if (id < 0 || id >= lim_.n_s) return Reject::kUnknownSensor;
    if (id <= last) return Reject::kInconsistent;
    last = id;
  }
  return Reject::kOk;
}

bool Inbound::AdmitAnyTickDone(const mission::TickDone& d) {
  return Admit(TickDone(d, std::clamp(d.tick, 0, lim_.max_tick)));
}

nlohmann::json Inbound::ToJson() const {
  nlohmann::json j = nlohmann::json::object();
  for (Reject r : AllRejects())
    if (counter_.count(r) > 0) j[RejectName(r)] = counter_.count(r);
  return j;
}

void Inbound::Carry(const nlohmann::json& counts) {
  for (Reject r : AllRejects())
    if (const auto it = counts.find(RejectName(r)); it != counts.end() && it->is_number_unsigned())
      counter_.Add(r, it->get<std::uint64_t>());
}

}  // namespace ipas::mission

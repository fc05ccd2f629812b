#include "mission/inbound.h"

#include <algorithm>

namespace ipas::mission {

Inbound::Inbound(const MissionSetup& m) {
  lim_.n_s = m.n_s;
  lim_.n_r = m.problem->grid.n_r();
  lim_.n_p = m.problem->basis.size();
  lim_.min_tick = 0;
  lim_.max_tick = m.final_tick;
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

}  // namespace ipas::mission

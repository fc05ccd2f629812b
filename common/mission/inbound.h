// Every sample a role takes is checked before it is used: a malformed or out-of-range one is
// dropped and counted by reason (the record's dropped_samples), never applied
// (docs/RELIABILITY.md). One checker per role, on the mission's limits. Pure: core only.
#pragma once

#include <nlohmann/json.hpp>

#include "ipas/validate.h"
#include "mission/ports.h"
#include "mission/setup.h"

namespace ipas::mission {

class Inbound {
 public:
  explicit Inbound(const MissionSetup& m);
  // The mission's limits with the accepted tick window [lo, hi].
  ValidationLimits Window(int lo, int hi) const;
  // Counts r (kOk is not counted); whether the sample is to be used.
  bool Admit(Reject r) { return counter_.Admit(r); }
  // A tick-done expected for tick `tick`: that tick (else stale or future), n_plans >= 0, every
  // command valid and issued at that tick, at most one per sensor (sorted by id), the dropped
  // sensors known ids, sorted, each once.
  Reject TickDone(const mission::TickDone& d, int tick) const;
  // A clock tick: a tick of the mission (else negative or future), its time_s that tick's
  // simulated time (k dt_kf; 0 for static IPAS), finite (else inconsistent or non-finite).
  Reject Clock(const ClockTick& c) const;
  // A tick-done of any tick of the mission, valid for its own tick (realtime; after the end).
  bool AdmitAnyTickDone(const mission::TickDone& d);
  const RejectCounter& counter() const { return counter_; }
  // {"reason": count} of the reasons seen.
  nlohmann::json ToJson() const;
  // Adds counts in ToJson()'s form (a restarted sensor's predecessor's); unknown reasons are
  // ignored.
  void Carry(const nlohmann::json& counts);

 private:
  ValidationLimits lim_;
  bool is_static_ = false;
  double dt_kf_ = 0.0;
  RejectCounter counter_;
};

}  // namespace ipas::mission

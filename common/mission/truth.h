// The field simulator's truth and referee, for either kind of mission: the true threat a sensor
// measures (before its own noise), the truth's advance by one tick, and the scores of the plans
// the actor published. Only the field simulator holds one. Pure: core only; no DDS.
#pragma once

#include <memory>
#include <vector>

#include "ipas/ipast.h"
#include "ipas/mission.h"
#include "mission/setup.h"

namespace ipas::mission {

// The referee's scores: IPAST fills `ipast` (incurred cost, true optima, per-plan true costs,
// P_inf, non-positive ticks), static IPAS `stat` (true optimum, one score per iteration).
struct RefereeScores {
  IpastMissionResult ipast;
  StaticMissionResult stat;
};

class Truth {
 public:
  virtual ~Truth() = default;
  virtual double Threat(int vertex) const = 0;
  virtual void Advance() = 0;
  virtual RefereeScores Score(std::vector<PlanRecord> plans) = 0;
  // IPAST: the truth's history Theta_0..Theta_k (null for static IPAS).
  virtual const FieldNode* field() const { return nullptr; }
};

std::unique_ptr<Truth> MakeTruth(const MissionSetup& m);

}  // namespace ipas::mission

// The in-process engine: every role of a mission (field simulator, N_S sensor agents, actor)
// in one process, wired by in-memory ports and advanced in turn until each has finished. The
// roles are the very schedules the DDS processes run (actor_role.h, sensor_role.h,
// field_role.h), so both engines give the same record by construction. Besides the record it
// offers what only one process can see: an observer with the truth and every node's filter at
// the end of each tick, and the referee's per-tick scores of the actor's estimate.
// Pure: core only; no DDS.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "ipas/ipast.h"
#include "ipas/mission.h"
#include "mission/setup.h"

namespace ipas::mission {

// Both throw std::invalid_argument("key: message") for options the scenario loader would refuse
// (ipas/options_check.h).

// IPAST (chapter 5). `watch` (optional): a path whose Var/eps1 is recorded at every tick (else
// the final path's); `observer` (optional) is called at the end of every tick.
IpastMissionResult RunInProcess(const IpastSetup& setup, const IpastOptions& options,
                                const std::vector<int>* watch = nullptr,
                                const IpastObserver& observer = nullptr);

// Static IPAS (chapter 2): sensor nodes with their own noise streams (seeded from noise_seed),
// the actor, and the referee's score of every iteration; `observer` (optional) is given each
// iteration with its score, in order.
StaticMissionResult RunInProcess(const StaticProblem& problem, const IpasOptions& options,
                                 const Eigen::VectorXd& theta_true, std::uint64_t noise_seed,
                                 const ScoredObserver& observer = nullptr);

}  // namespace ipas::mission

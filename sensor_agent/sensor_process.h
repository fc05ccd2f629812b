// ipas_sensor_agent's process: one sensor agent's role (mission/sensor_role.h) on Fast DDS ports.
#pragma once

#include "config/scenario.h"
#include "runtime/process_options.h"

namespace ipas::sensor_agent {

// Exit codes: 0 done, 3 a peer did not answer within the bound (the reason is logged).
int Run(const config::Scenario& sc, const runtime::ProcessOptions& o);

// The RTPS participant id of sensor `id`'s k-th restart (k >= 1): one no earlier process of the
// mission had (100..199; the actor's restarts take 60..99), so that it never inherits a dead
// process's shared-memory port.
int RestartedSensorParticipantId(int id, int n_s, int k);

}  // namespace ipas::sensor_agent

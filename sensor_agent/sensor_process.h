// ipas_sensor_agent's process: one sensor agent's role (mission/sensor_role.h) on Fast DDS ports.
#pragma once

#include "config/scenario.h"
#include "runtime/process_options.h"

namespace ipas::sensor_agent {

// Exit codes: 0 done, 3 a peer did not answer within the bound (the reason is logged).
int Run(const config::Scenario& sc, const runtime::ProcessOptions& o);

}  // namespace ipas::sensor_agent

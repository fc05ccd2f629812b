// ipas_field_sim's process: the field simulator's role (mission/field_role.h) on Fast DDS
// ports. Writes the referee's scores as JSON to --out.
#pragma once

#include "config/scenario.h"
#include "runtime/process_options.h"

namespace ipas::field_sim {

// Exit codes: 0 done, 3 a peer did not answer within the bound (the reason is logged).
int Run(const config::Scenario& sc, const runtime::ProcessOptions& o);

}  // namespace ipas::field_sim

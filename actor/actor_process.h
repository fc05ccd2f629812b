// ipas_actor's process: the actor's role (mission/actor_role.h) on Fast DDS ports, with its
// checkpoint files (--checkpoint, --resume). Writes the actor's outcome as JSON to --out.
#pragma once

#include "config/scenario.h"
#include "runtime/process_options.h"

namespace ipas::actor {

// Exit codes: 0 done, 3 a peer did not answer within the bound (the reason is logged).
int Run(const config::Scenario& sc, const runtime::ProcessOptions& o);

// The RTPS participant id of the actor's K-th restart (K >= 1): one no earlier incarnation had
// (the first had the first free one, 0..N_S+1 on one host).
int RestartedParticipantId(int k);

}  // namespace ipas::actor

// The DDS-Security credentials a secured mission needs, made on demand by tools/make_security.
#pragma once

#include "config/scenario.h"

namespace ipas::cli {

// DDS-Security (scenario security.enabled): makes sure security.dir holds the credentials of
// every role (field_sim, actor, sensor_0 .. sensor_{N_S-1}, monitor), running tools/make_security
// DIR --sensors N_S (or $IPAS_MAKE_SECURITY) for the ones it lacks, and for roles whose
// permissions do not yet allow the mission partitions (docs/PROTOCOL.md, Mission identity;
// credentials made before missions had partitions). No-op when security is off. Throws
// std::runtime_error when the script fails.
void EnsureSecurityCredentials(const config::Scenario& sc);

}  // namespace ipas::cli

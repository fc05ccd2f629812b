// The mission of a scenario, for either kind (it owns its problem): what every engine and every
// process builds its roles from.
#pragma once

#include "config/scenario.h"
#include "mission/setup.h"

namespace ipas::config {

mission::MissionSetup MakeMission(const Scenario& sc);

}  // namespace ipas::config

// An injected fault (scenario faults.inject) striking this process: SIGKILL itself, or SIGSTOP
// itself with a detached shell that sends SIGCONT `seconds` after the stop. Which fault strikes
// when is the role's decision (mission/); this only carries it out.
#pragma once

#include "ipas/ipast.h"

namespace ipas::runtime {

void StrikeProcess(int tick, const SensorFault& f);

}  // namespace ipas::runtime

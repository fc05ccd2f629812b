// The shared command line of the three mission processes: --scenario, --domain, --out, --wait
// (and --id for a sensor agent), scenario validation, signal handlers, exit codes.
#pragma once

#include "config/scenario.h"
#include "runtime/process_options.h"

namespace ipas::runtime {

using ProcessFn = int (*)(const config::Scenario&, const ProcessOptions&);

// Exit codes: 0 done, 2 bad arguments or scenario, 3 a peer did not answer, 4 DDS error,
// 5 a file the process must write (its --out, the actor's checkpoint) could not be written.
inline constexpr int kExitFileNotWritten = 5;
int ProcessMain(int argc, char** argv, const char* name, const char* what, ProcessFn fn,
                bool takes_sensor_id);

}  // namespace ipas::runtime

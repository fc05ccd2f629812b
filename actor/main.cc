// ipas_actor: the actor of a mission (IPAS or IPAST) over Fast DDS: the Kalman filter, the
// planner, the sensor commands, the checkpoints (actor_process.h).
#include "actor/actor_process.h"
#include "runtime/process_main.h"

int main(int argc, char** argv) {
  return ipas::runtime::ProcessMain(argc, argv, "ipas_actor",
                                    "the actor: Kalman filter, IPAST, planning, commands",
                                    ipas::actor::Run, false);
}

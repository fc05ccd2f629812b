// ipas_sensor_agent: one mobile sensor of a mission over Fast DDS (sensor_process.h).
#include "runtime/process_main.h"
#include "sensor_agent/sensor_process.h"

int main(int argc, char** argv) {
  return ipas::runtime::ProcessMain(argc, argv, "ipas_sensor_agent", "one mobile sensor",
                                    ipas::sensor_agent::Run, true);
}

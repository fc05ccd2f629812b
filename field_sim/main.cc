// ipas_field_sim: the field-truth simulator, clock master and referee of a mission over Fast DDS
// (field_process.h).
#include "field_sim/field_process.h"
#include "runtime/process_main.h"

int main(int argc, char** argv) {
  return ipas::runtime::ProcessMain(argc, argv, "ipas_field_sim",
                                    "the field-truth simulator, clock master and referee",
                                    ipas::field_sim::Run, false);
}

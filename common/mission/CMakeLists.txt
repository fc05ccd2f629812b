# ipas_mission: may include util/, field/, estimation/, planning/ and ipas/ only.
# The roles' schedules (field simulator, sensor agent, actor), their ports and the in-process
# engine.
add_library(ipas_mission STATIC
  setup.cc
  truth.cc
  actor_core.cc
  inbound.cc
  consensus_step.cc
  sensor_role.cc
  field_role.cc
  actor_role.cc
  inproc_engine.cc
  file_journal.cc
  sensor_checkpoint.cc
)
add_library(ipas::mission ALIAS ipas_mission)
ipas_layer(ipas_mission)
target_link_libraries(ipas_mission PUBLIC ipas_ipas)

# ipas_config: may include util/, field/, estimation/, planning/, ipas/ and mission/ only.
add_library(ipas_config STATIC
  yaml_reader.cc
  scenario.cc
  scenario_check.cc
  scenario_limits.cc
  scenario_problem.cc
  scenario_estimation.cc
  scenario_time_varying.cc
  scenario_deployment.cc
  scenario_faults.cc
  mission_setup.cc
)
add_library(ipas::config ALIAS ipas_config)
ipas_layer(ipas_config)
target_link_libraries(ipas_config PUBLIC ipas_mission PRIVATE yaml-cpp)

# ipas::core: the pure core library (no DDS, no generated IDL code).
add_library(ipas_core STATIC
  field/grid.cc
  field/basis.cc
  field/moving_peaks.cc
  field/dynamics.cc
  field/basis_check.cc
  field/dynamics_check.cc
  estimation/static_estimator.cc
  estimation/path_variance.cc
  estimation/kalman.cc
  estimation/consensus.cc
  estimation/network.cc
  estimation/network_check.cc
  estimation/consistency.cc
  estimation/actor_estimator.cc
  planning/graph_search.cc
  planning/time_expanded.cc
  planning/multires.cc
  planning/no_wait_graph.cc
  ipas/problem.cc
  ipas/ipas.cc
  ipas/mission.cc
  ipas/baselines.cc
  ipas/ipast.cc
  ipas/static_nodes.cc
  ipas/validate.cc
  ipas/actor_journal.cc
  ipas/options_check.cc
  config/yaml_reader.cc
  config/scenario.cc
  config/scenario_check.cc
  config/scenario_problem.cc
  config/scenario_estimation.cc
  config/scenario_time_varying.cc
  config/scenario_deployment.cc
  config/scenario_faults.cc
  record/run_record.cc
  record/ipast_json.cc
  util/option_problem.cc
)
add_library(ipas::core ALIAS ipas_core)
target_include_directories(ipas_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_features(ipas_core PUBLIC cxx_std_17)
target_compile_options(ipas_core PRIVATE ${IPAS_WARNINGS})
target_link_libraries(ipas_core
  PUBLIC Eigen3::Eigen
  PUBLIC nlohmann_json::nlohmann_json
  PRIVATE yaml-cpp Threads::Threads)

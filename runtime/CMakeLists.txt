# ipas::runtime: what every mission process shares (runtime -> transport, record, core): the
# mission from the scenario, the DDS participant, the role driver (bounded waits, peer watch),
# fault strikes, wire conversion, the consensus link, the command line.
add_library(ipas_runtime STATIC process.cc process_main.cc faults.cc consensus_link.cc)
add_library(ipas::runtime ALIAS ipas_runtime)
target_include_directories(ipas_runtime PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(ipas_runtime PUBLIC ipas::core ipas::transport CLI11::CLI11 spdlog::spdlog)
target_compile_options(ipas_runtime PRIVATE ${IPAS_WARNINGS})

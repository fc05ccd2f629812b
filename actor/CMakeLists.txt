# ipas_actor: this role's process (its DDS ports and main) over ipas::runtime.
add_library(ipas_actor_process STATIC actor_process.cc actor_ports.cc)
target_include_directories(ipas_actor_process PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(ipas_actor_process PUBLIC ipas::runtime)
target_compile_options(ipas_actor_process PRIVATE ${IPAS_WARNINGS})

add_executable(ipas_actor main.cc)
target_link_libraries(ipas_actor PRIVATE ipas_actor_process)
target_compile_options(ipas_actor PRIVATE ${IPAS_WARNINGS})
set_target_properties(ipas_actor PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# ipas_sensor_agent: this role's process (its DDS ports and main) over ipas::runtime.
add_library(ipas_sensor_agent_process STATIC sensor_process.cc)
target_include_directories(ipas_sensor_agent_process PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(ipas_sensor_agent_process PUBLIC ipas::runtime)
target_compile_options(ipas_sensor_agent_process PRIVATE ${IPAS_WARNINGS})

add_executable(ipas_sensor_agent main.cc)
target_link_libraries(ipas_sensor_agent PRIVATE ipas_sensor_agent_process)
target_compile_options(ipas_sensor_agent PRIVATE ${IPAS_WARNINGS})
set_target_properties(ipas_sensor_agent PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

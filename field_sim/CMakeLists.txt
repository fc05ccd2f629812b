# ipas_field_sim: this role's process (its DDS ports and main) over ipas::runtime.
add_library(ipas_field_sim_process STATIC field_process.cc)
target_include_directories(ipas_field_sim_process PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(ipas_field_sim_process PUBLIC ipas::runtime)
target_compile_options(ipas_field_sim_process PRIVATE ${IPAS_WARNINGS})

add_executable(ipas_field_sim main.cc)
target_link_libraries(ipas_field_sim PRIVATE ipas_field_sim_process)
target_compile_options(ipas_field_sim PRIVATE ${IPAS_WARNINGS})
set_target_properties(ipas_field_sim PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# ipas::transport: the DDS layer the processes are built on (participant from XML profiles,
# typed endpoints, shutdown on signals). Depends on Fast DDS and ipas::idl, never on ipas::core.
add_library(ipas_transport STATIC
  participant.cc
  shutdown.cc
  shm_files.cc
)
add_library(ipas::transport ALIAS ipas_transport)
target_include_directories(ipas_transport PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_features(ipas_transport PUBLIC cxx_std_17)
target_compile_options(ipas_transport PRIVATE ${IPAS_WARNINGS})
target_compile_definitions(ipas_transport PRIVATE IPAS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(ipas_transport
  PUBLIC ipas::idl fastrtps fastcdr Threads::Threads)

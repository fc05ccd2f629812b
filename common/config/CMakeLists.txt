# ipas_config: may include util/, field/, estimation/, planning/ and ipas/ only.
add_library(ipas_config STATIC
  yaml_reader.cc
  scenario.cc
)
add_library(ipas::config ALIAS ipas_config)
ipas_layer(ipas_config)
target_link_libraries(ipas_config PUBLIC ipas_ipas PRIVATE yaml-cpp)

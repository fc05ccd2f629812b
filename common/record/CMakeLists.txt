# ipas_record: may include util/, field/, estimation/, planning/, ipas/, mission/ and config/ only.
add_library(ipas_record STATIC
  run_record.cc
  ipast_json.cc
)
add_library(ipas::record ALIAS ipas_record)
ipas_layer(ipas_record)
target_link_libraries(ipas_record PUBLIC ipas_config nlohmann_json::nlohmann_json)

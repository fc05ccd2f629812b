# ipas_util: header-only; may include the standard library only (no other folder of common/).
add_library(ipas_util INTERFACE)
add_library(ipas::util ALIAS ipas_util)
ipas_layer(ipas_util)

# ipas_util: may include the standard library only (no other folder of common/).
add_library(ipas_util STATIC option_problem.cc file_write.cc)
add_library(ipas::util ALIAS ipas_util)
ipas_layer(ipas_util)

# ipas_field: may include util/ only.
add_library(ipas_field STATIC
  grid.cc
  basis.cc
  moving_peaks.cc
  released_study_record.cc
  dynamics.cc
  basis_check.cc
  dynamics_check.cc
)
add_library(ipas::field ALIAS ipas_field)
ipas_layer(ipas_field)
target_link_libraries(ipas_field PUBLIC ipas_util Eigen3::Eigen)

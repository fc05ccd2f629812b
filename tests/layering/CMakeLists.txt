# The layering of common/ (see common/CMakeLists.txt), checked per library with the compiler and
# that library's own include path (its include directories and those of everything it links):
# every header of the folders it may include compiles, every header of the folders it may not
# include is not found, and no quoted #include in its folder escapes the include roots ("../").
# The rule is written out here, independently of the link graph that enforces it.
set(_may_include_util       util)
set(_may_include_field      util field)
set(_may_include_estimation util field estimation)
set(_may_include_planning   util field planning)
set(_may_include_ipas       util field estimation planning ipas)
set(_may_include_mission    util field estimation planning ipas mission)
set(_may_include_config     util field estimation planning ipas mission config)
set(_may_include_record     util field estimation planning ipas mission config record)
set(_folders util field estimation planning ipas mission config record)
# The compiler's own include directories, which the build never passes as -I either.
string(REPLACE ";" "|" _implicit "${CMAKE_CXX_IMPLICIT_INCLUDE_DIRECTORIES}")

foreach(folder ${_folders})
  set(forbidden ${_folders})
  list(REMOVE_ITEM forbidden ${_may_include_${folder}})
  string(REPLACE ";" "," allowed "${_may_include_${folder}}")
  string(REPLACE ";" "," forbidden "${forbidden}")
  set(_dirs "$<TARGET_PROPERTY:ipas_${folder},INCLUDE_DIRECTORIES>")
  add_test(NAME layering.${folder}
           COMMAND ${CMAKE_COMMAND}
                   -DCOMPILER=${CMAKE_CXX_COMPILER}
                   "-DINCLUDES=$<JOIN:${_dirs},|>"
                   "-DIMPLICIT=${_implicit}"
                   -DCOMMON=${PROJECT_SOURCE_DIR}/common
                   -DFOLDER=${folder}
                   -DALLOWED=${allowed}
                   "-DFORBIDDEN=${forbidden}"
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/${folder}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/check_layer.cmake)
  set_tests_properties(layering.${folder} PROPERTIES LABELS unit TIMEOUT 120)
endforeach()

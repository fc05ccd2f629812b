# Checks the include rule of the library of common/<FOLDER> (see CMakeLists.txt here).
#   COMPILER   the C++ compiler
#   INCLUDES   the library's include directories, separated by |
#   IMPLICIT   the compiler's own include directories, separated by | (left out of the -I flags)
#   COMMON     the common/ source directory
#   FOLDER     the folder under test
#   ALLOWED    the folders it may include (its own among them), separated by commas
#   FORBIDDEN  the folders it may not include, separated by commas (may be empty)
#   WORK       a scratch directory for the probe files
# Fails (FATAL_ERROR) with the reason on the first violation.
cmake_minimum_required(VERSION 3.22)

string(REPLACE "|" ";" includes "${INCLUDES}")
string(REPLACE "|" ";" implicit "${IMPLICIT}")
list(REMOVE_DUPLICATES includes)
if(implicit)
  list(REMOVE_ITEM includes ${implicit})
endif()
string(REPLACE "," ";" allowed "${ALLOWED}")
string(REPLACE "," ";" forbidden "${FORBIDDEN}")
set(flags -std=c++17 -fsyntax-only)
foreach(dir IN LISTS includes)
  list(APPEND flags "-I${dir}")
endforeach()
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}")

function(compile source result output)
  execute_process(COMMAND ${COMPILER} ${flags} ${source}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
  set(${result} ${rc} PARENT_SCOPE)
  set(${output} "${out}" PARENT_SCOPE)
endfunction()

# 1. Every header of every allowed folder compiles: the include path is complete, so a failure
#    below means a header was not found, not that the probe is broken.
set(probe "")
foreach(folder IN LISTS allowed)
  file(GLOB headers RELATIVE "${COMMON}" "${COMMON}/${folder}/*.h")
  foreach(header IN LISTS headers)
    string(APPEND probe "#include \"${header}\"\n")
  endforeach()
endforeach()
file(WRITE "${WORK}/allowed.cc" "${probe}")
compile("${WORK}/allowed.cc" rc out)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "ipas_${FOLDER}: the headers of ${ALLOWED} do not compile with its include "
                      "path:\n${out}")
endif()
list(LENGTH includes n_dirs)
message(STATUS "ipas_${FOLDER}: the headers of ${ALLOWED} compile (${n_dirs} include directories)")

# 2. Every header of every forbidden folder is not found (a wrong-way include fails to compile).
foreach(folder IN LISTS forbidden)
  file(GLOB headers RELATIVE "${COMMON}" "${COMMON}/${folder}/*.h")
  if(NOT headers)
    message(FATAL_ERROR "no headers in ${COMMON}/${folder}")
  endif()
  foreach(header IN LISTS headers)
    string(MAKE_C_IDENTIFIER "${header}" name)
    file(WRITE "${WORK}/wrong_way_${name}.cc" "#include \"${header}\"\n")
    compile("${WORK}/wrong_way_${name}.cc" rc out)
    string(REPLACE "." "\\." pattern "${header}")
    if(rc EQUAL 0)
      message(FATAL_ERROR "ipas_${FOLDER} can include \"${header}\", which its rule forbids")
    endif()
    # gcc: "fatal error: ipas/ipas.h: No such file or directory"; clang: "'ipas/ipas.h' file
    # not found".
    if(NOT out MATCHES "${pattern}'?:? (No such file or directory|file not found)")
      message(FATAL_ERROR "ipas_${FOLDER}: #include \"${header}\" failed, but not because the "
                          "header was not found:\n${out}")
    endif()
  endforeach()
  message(STATUS "ipas_${FOLDER}: every header of ${folder}/ is refused (not found)")
endforeach()

# 3. No quoted include in the folder leaves the include roots: each names "<allowed>/<file>"
#    (a path like "../ipas/ipas.h" would be found relative to the including file).
string(REPLACE ";" "|" alternatives "${allowed}")
file(GLOB sources "${COMMON}/${FOLDER}/*.h" "${COMMON}/${FOLDER}/*.cc")
foreach(source IN LISTS sources)
  file(STRINGS "${source}" lines REGEX "^[ \t]*#[ \t]*include[ \t]*\"")
  foreach(line IN LISTS lines)
    string(REGEX REPLACE "^[ \t]*#[ \t]*include[ \t]*\"([^\"]*)\".*" "\\1" path "${line}")
    if(NOT path MATCHES "^(${alternatives})/[A-Za-z0-9_]+\\.h$")
      message(FATAL_ERROR "${source}: #include \"${path}\" is not \"<folder>/<header>.h\" for a "
                          "folder ipas_${FOLDER} may include (${ALLOWED})")
    endif()
  endforeach()
endforeach()
message(STATUS "ipas_${FOLDER}: every quoted include in ${FOLDER}/ names an allowed folder")

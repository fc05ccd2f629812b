# libFuzzer targets (docs/RELIABILITY.md, Bad input tried), only with -DIPAS_FUZZ=ON and clang
# (tools/fuzz). Everything in this build is compiled with
# -fsanitize=fuzzer-no-link,address,undefined (root CMakeLists). CTest label fuzz: each target runs
# for IPAS_FUZZ_SECONDS (default 20) from its seed corpus.
set(IPAS_FUZZ_SECONDS 20 CACHE STRING "Seconds each fuzz target runs under ctest -L fuzz")

add_executable(scenario_fuzz scenario_fuzz.cc)
target_link_libraries(scenario_fuzz PRIVATE ipas::core)
add_executable(sample_fuzz sample_fuzz.cc)
target_link_libraries(sample_fuzz PRIVATE ipas::core ipas::idl fastrtps fastcdr)
target_include_directories(sample_fuzz PRIVATE ${PROJECT_SOURCE_DIR})
foreach(t scenario_fuzz sample_fuzz)
  target_compile_options(${t} PRIVATE -fsanitize=fuzzer)
  target_link_options(${t} PRIVATE -fsanitize=fuzzer)
  set_target_properties(${t} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
endforeach()

# Corpora: a working directory each in the build tree (grows across runs), seeded from the
# repository's scenarios (scenario) and from tests/fuzz/seeds/sample.
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/corpus/scenario ${CMAKE_CURRENT_BINARY_DIR}/corpus/sample)
# IPAS_FUZZ_RUNS > 0 with IPAS_FUZZ_SEED: a fixed number of inputs from a fixed seed, so a run
# (CI's) is repeatable; else IPAS_FUZZ_SECONDS of wall time from a random seed.
set(IPAS_FUZZ_RUNS 0 CACHE STRING "Inputs per fuzz target (0: use IPAS_FUZZ_SECONDS)")
set(IPAS_FUZZ_SEED 0 CACHE STRING "libFuzzer -seed (0: random)")
if(IPAS_FUZZ_RUNS GREATER 0)
  set(_bound -runs=${IPAS_FUZZ_RUNS} -seed=${IPAS_FUZZ_SEED})
else()
  set(_bound -max_total_time=${IPAS_FUZZ_SECONDS})
endif()
set(_env "ASAN_OPTIONS=allocator_may_return_null=1:detect_leaks=0;UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1")
add_test(NAME fuzz.scenario
         COMMAND scenario_fuzz ${_bound} -timeout=10 -rss_limit_mb=2048
                 -max_len=8192 -dict=${CMAKE_CURRENT_SOURCE_DIR}/scenario.dict
                 ${CMAKE_CURRENT_BINARY_DIR}/corpus/scenario ${PROJECT_SOURCE_DIR}/configs)
add_test(NAME fuzz.sample
         COMMAND sample_fuzz ${_bound} -timeout=10 -rss_limit_mb=2048
                 -max_len=4096 ${CMAKE_CURRENT_BINARY_DIR}/corpus/sample ${CMAKE_CURRENT_SOURCE_DIR}/seeds/sample)
set_tests_properties(fuzz.scenario fuzz.sample PROPERTIES LABELS fuzz
                     TIMEOUT 600 ENVIRONMENT "${_env}")

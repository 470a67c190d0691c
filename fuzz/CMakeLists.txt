# libFuzzer targets for the readers of user input (MAXINFO_FUZZ=ON, clang only; scripts/fuzz.sh).
# The top-level CMakeLists adds -fsanitize=fuzzer-no-link,address,undefined to every module so
# the project's own code is coverage-instrumented; each target here links libFuzzer's main.
function(maxinfo_add_fuzzer name)
  cmake_parse_arguments(F "" "" "LIBS" ${ARGN})
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${F_LIBS})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
endfunction()

maxinfo_add_fuzzer(fuzz_config LIBS maxinfo::bandits)
maxinfo_add_fuzzer(fuzz_csv LIBS maxinfo::core)
maxinfo_add_fuzzer(fuzz_mdp LIBS maxinfo::tabular)
maxinfo_add_fuzzer(fuzz_arms LIBS maxinfo::bandits)
maxinfo_add_fuzzer(fuzz_sweep LIBS maxinfo_experiments)
maxinfo_add_fuzzer(fuzz_sweep_result LIBS maxinfo_experiments)
add_custom_target(fuzzers DEPENDS fuzz_config fuzz_csv fuzz_mdp fuzz_arms fuzz_sweep
                                  fuzz_sweep_result)

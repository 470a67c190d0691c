maxinfo_add_test(test_cli LABEL unit
  SERIAL_TESTS "CliFaults.*:CliReliability.*:*Signal*:*Interrupt*:*Held*:*Kill*"
  SOURCES test_cli_gp.cpp test_cli_bandit.cpp test_cli_reliability.cpp test_cli_faults.cpp
          test_cli_sweep.cpp test_cli_sweep_hostile.cpp test_cli_registered.cpp test_cli_labels.cpp
          test_cli_values.cpp test_sweep_report.cpp test_sweep_aggregate.cpp
  LIBS maxinfo::core maxinfo_experiments nlohmann_json::nlohmann_json GTest::gmock)
# test_cli_common (label unit): what every command shares, the one CLI test the build without
# deep/ runs (scripts/test.sh builds only it and maxinfo there).
maxinfo_add_test(test_cli_common LABEL unit SOURCES test_cli_common.cpp
  LIBS maxinfo::core nlohmann_json::nlohmann_json GTest::gmock)
foreach(t test_cli test_cli_common)
  target_compile_definitions(${t} PRIVATE MAXINFO_BINARY="$<TARGET_FILE:maxinfo>"
                                          MAXINFO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(${t} maxinfo)
  # their deep commands go through maxinfo to maxinfo-deep (not in the sanitizer build)
  if(MAXINFO_WITH_DEEP AND NOT MAXINFO_SANITIZE)
    add_dependencies(${t} maxinfo-deep)
  endif()
endforeach()
# test_sweep_file (label unit): the sweep-file reader's integer refusals, read_sweep_file on its
# own and through `maxinfo sweep plan`.
maxinfo_add_test(test_sweep_file LABEL unit SOURCES test_sweep_file.cpp
  LIBS maxinfo_experiments GTest::gmock)
target_compile_definitions(test_sweep_file PRIVATE MAXINFO_BINARY="$<TARGET_FILE:maxinfo>")
add_dependencies(test_sweep_file maxinfo)
# The CLI with one more policy (round_robin_policy.cpp), bandit problem and tabular environment
# (registered_problems.cpp) registered from test files: adding one is one file and one
# registration call.
add_executable(maxinfo-test-policy ${PROJECT_SOURCE_DIR}/experiments/main.cpp round_robin_policy.cpp
                                   registered_problems.cpp)
target_compile_definitions(maxinfo-test-policy PRIVATE MAXINFO_WITH_DEEP=0)
target_link_libraries(maxinfo-test-policy PRIVATE maxinfo_experiments)
target_compile_definitions(test_cli PRIVATE
  MAXINFO_TEST_POLICY_BINARY="$<TARGET_FILE:maxinfo-test-policy>")
add_dependencies(test_cli maxinfo-test-policy)
# Built without deep/, the tests of deep commands check the "not built" error instead; the
# sanitizer build configures deep/ but does not build maxinfo-deep (no libtorch under ASan).
foreach(t test_cli test_cli_common)
  target_compile_definitions(${t} PRIVATE
  MAXINFO_TEST_WITH_DEEP=$<IF:$<BOOL:${MAXINFO_WITH_DEEP}>,1,0>
  MAXINFO_TEST_DEEP_BINARY=$<IF:$<AND:$<BOOL:${MAXINFO_WITH_DEEP}>,$<NOT:$<BOOL:${MAXINFO_SANITIZE}>>>,1,0>)
endforeach()
if(NOT MAXINFO_WITH_DEEP)
  return()
endif()
# test_cli_deep (label deep): `maxinfo deep` end to end (trains small networks with libtorch).
maxinfo_add_test(test_cli_deep LABEL deep SERIAL_TESTS "*Kill*:*Signal*:*Sigterm*"
  SOURCES test_cli_deep.cpp
  LIBS maxinfo::core nlohmann_json::nlohmann_json GTest::gmock)
# The deep CLI with one more agent (uniform_random_agent.cpp), task (short_pendulum_env.cpp) and
# bonus (squared_action_bonus.cpp) registered from test files: adding one is one file and one
# registration call.
add_executable(maxinfo-deep-test-agent ${PROJECT_SOURCE_DIR}/experiments/main.cpp
                                       uniform_random_agent.cpp short_pendulum_env.cpp
                                       squared_action_bonus.cpp)
target_compile_definitions(maxinfo-deep-test-agent PRIVATE MAXINFO_WITH_DEEP=1)
target_link_libraries(maxinfo-deep-test-agent PRIVATE maxinfo_experiments_deep)
maxinfo_use_torch_pch(maxinfo-deep-test-agent
                      SKIP ${PROJECT_SOURCE_DIR}/experiments/main.cpp short_pendulum_env.cpp)
target_compile_definitions(test_cli_deep PRIVATE MAXINFO_BINARY="$<TARGET_FILE:maxinfo>"
                                                MAXINFO_DEEP_BINARY="$<TARGET_FILE:maxinfo-deep>"
                                                MAXINFO_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  MAXINFO_TEST_AGENT_BINARY="$<TARGET_FILE:maxinfo-deep-test-agent>")
add_dependencies(test_cli_deep maxinfo maxinfo-deep maxinfo-deep-test-agent)
# test_cli_deep_reliability (label deep): resume checks, a full disk, kills during plots.
maxinfo_add_test(test_cli_deep_reliability LABEL deep SERIAL_TESTS "*Kill*:*Signal*:*Sigterm*"
  SOURCES test_cli_deep_reliability.cpp
  LIBS maxinfo::core nlohmann_json::nlohmann_json GTest::gmock)
target_compile_definitions(test_cli_deep_reliability PRIVATE
  MAXINFO_BINARY="$<TARGET_FILE:maxinfo>" MAXINFO_DEEP_BINARY="$<TARGET_FILE:maxinfo-deep>")
add_dependencies(test_cli_deep_reliability maxinfo maxinfo-deep)

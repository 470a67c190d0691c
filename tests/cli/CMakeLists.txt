maxinfo_add_test(test_cli LABEL unit
  SOURCES test_cli_gp.cpp test_cli_bandit.cpp
  LIBS maxinfo::core nlohmann_json::nlohmann_json GTest::gmock)
target_compile_definitions(test_cli PRIVATE MAXINFO_BINARY="$<TARGET_FILE:maxinfo>"
                                           MAXINFO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_cli maxinfo)

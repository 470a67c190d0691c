# test_tabular (unit) holds the library tests and the `maxinfo tabular` end-to-end runs;
# test_tabular_theory (theory) the Theorem 3.1 checks with their broken variants and DeepSea.
maxinfo_add_test(test_tabular LABEL unit
  SOURCES test_tabular_unit.cpp test_cli_tabular.cpp test_tabular_options.cpp
  LIBS maxinfo::tabular nlohmann_json::nlohmann_json GTest::gmock)
target_compile_definitions(test_tabular PRIVATE MAXINFO_BINARY="$<TARGET_FILE:maxinfo>"
                                               MAXINFO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_tabular maxinfo)
maxinfo_add_test(test_tabular_theory LABEL theory
  SOURCES test_tabular_theory.cpp
  LIBS maxinfo::tabular GTest::gmock)

# test_cluster (cluster): `maxinfo sweep` against a real Slurm (scripts/slurm.sh start; SLURM_CONF
# set). Run by scripts/test.sh's cluster phase; without a running Slurm these tests fail.
maxinfo_add_test(test_cluster LABEL cluster
  SOURCES test_cluster_sweep.cpp
  LIBS maxinfo::core nlohmann_json::nlohmann_json GTest::gmock)
target_include_directories(test_cluster PRIVATE ${PROJECT_SOURCE_DIR}/tests/cli)
target_compile_definitions(test_cluster PRIVATE MAXINFO_BINARY="$<TARGET_FILE:maxinfo>")
add_dependencies(test_cluster maxinfo maxinfo-deep)

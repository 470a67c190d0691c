maxinfo_add_test(test_gp LABEL unit
  SOURCES test_kernel.cpp test_gaussian_process.cpp test_likelihood.cpp test_information_gain.cpp
          test_optimizer.cpp test_random_features.cpp
          test_pathwise_sample.cpp test_acquisition_optimizer.cpp test_cli_gp_fit.cpp
  LIBS maxinfo::gp nlohmann_json::nlohmann_json GTest::gmock)
# test_cli_gp_fit.cpp runs `maxinfo gp` end to end
target_compile_definitions(test_gp PRIVATE MAXINFO_BINARY="$<TARGET_FILE:maxinfo>"
                                           MAXINFO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_gp maxinfo)

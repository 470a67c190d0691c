maxinfo_add_test(test_gp LABEL unit
  SOURCES test_kernel.cpp test_gaussian_process.cpp test_likelihood.cpp test_information_gain.cpp
          test_optimizer.cpp test_random_features.cpp
          test_pathwise_sample.cpp test_acquisition_optimizer.cpp
  LIBS maxinfo::gp GTest::gmock)

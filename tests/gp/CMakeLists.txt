maxinfo_add_test(test_gp LABEL unit
  SOURCES test_kernel.cpp test_gaussian_process.cpp test_likelihood.cpp test_information_gain.cpp
          test_optimizer.cpp
  LIBS maxinfo::gp GTest::gmock)

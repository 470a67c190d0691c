maxinfo_add_test(test_bandits LABEL unit
  SOURCES test_problem.cpp test_belief.cpp test_policy.cpp test_runner.cpp test_test_functions.cpp
  LIBS maxinfo::bandits GTest::gmock)
maxinfo_add_test(test_bandits_theory LABEL theory
  SOURCES test_theory.cpp
  LIBS maxinfo::bandits GTest::gmock)

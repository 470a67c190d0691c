maxinfo_add_module(bandits COMPONENT bandits
  SOURCES problem.cpp belief.cpp policies.cpp runner.cpp domain.cpp test_functions.cpp
  PUBLIC maxinfo::core maxinfo::gp Eigen3::Eigen)
maxinfo_install_headers(bandits bandits)

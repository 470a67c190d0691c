maxinfo_add_module(tabular
  SOURCES mdp.cpp soft_bellman.cpp environments.cpp dirichlet.cpp checks.cpp agents.cpp
          experiment.cpp
  PUBLIC maxinfo::core Eigen3::Eigen)

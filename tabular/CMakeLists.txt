maxinfo_add_module(tabular COMPONENT tabular
  SOURCES mdp.cpp soft_bellman.cpp environments.cpp dirichlet.cpp checks.cpp agents.cpp
          experiment.cpp
  PUBLIC maxinfo::core Eigen3::Eigen)
maxinfo_install_headers(tabular tabular)

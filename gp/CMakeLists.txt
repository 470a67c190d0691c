maxinfo_add_module(gp
  SOURCES kernel.cpp gaussian_process.cpp posterior_cache.cpp optimizer.cpp likelihood.cpp
          information_gain.cpp
  PUBLIC maxinfo::core Eigen3::Eigen
  PRIVATE NLopt::nlopt)

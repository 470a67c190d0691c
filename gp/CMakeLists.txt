maxinfo_add_module(gp COMPONENT gp
  SOURCES kernel.cpp gaussian_process.cpp posterior_cache.cpp optimizer.cpp likelihood.cpp
          information_gain.cpp random_features.cpp
          pathwise_sample.cpp acquisition_optimizer.cpp
  PUBLIC maxinfo::core Eigen3::Eigen
  PRIVATE NLopt::nlopt)
maxinfo_install_headers(gp gp)

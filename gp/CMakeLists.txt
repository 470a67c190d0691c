add_library(maxinfo_gp
  kernel.cpp
  gaussian_process.cpp
  posterior_cache.cpp
  optimizer.cpp
  likelihood.cpp
  information_gain.cpp
)
add_library(maxinfo::gp ALIAS maxinfo_gp)
target_include_directories(maxinfo_gp PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(maxinfo_gp PUBLIC maxinfo::core Eigen3::Eigen PRIVATE NLopt::nlopt)

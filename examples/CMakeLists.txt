# The examples as an out-of-tree consumer of an installed maxinfo:
#   cmake -S examples -B build/examples -DCMAKE_PREFIX_PATH=PREFIX [-DMAXINFO_EXAMPLES_DEEP=ON]
# They use only find_package(maxinfo) and its imported targets, with this project's own flags.
cmake_minimum_required(VERSION 3.25)
project(maxinfo_examples LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
option(MAXINFO_EXAMPLES_DEEP "Also build the MaxInfoSAC example (needs maxinfo's deep component)" OFF)

find_package(maxinfo 0.1 REQUIRED COMPONENTS bandits tabular)
add_executable(gp_posterior gp_posterior.cpp)
target_link_libraries(gp_posterior PRIVATE maxinfo::gp)
add_executable(bandit_eps_maxinfo bandit_eps_maxinfo.cpp)
target_link_libraries(bandit_eps_maxinfo PRIVATE maxinfo::bandits)
add_executable(tabular_soft_bellman tabular_soft_bellman.cpp)
target_link_libraries(tabular_soft_bellman PRIVATE maxinfo::tabular)

if(MAXINFO_EXAMPLES_DEEP)
  find_package(maxinfo 0.1 REQUIRED COMPONENTS deep)
  add_executable(deep_maxinfosac_mjcf deep_maxinfosac_mjcf.cpp)
  target_link_libraries(deep_maxinfosac_mjcf PRIVATE maxinfo::deep_train)
endif()

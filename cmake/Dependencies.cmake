# Finds every dependency; a missing one stops CMake with the Debian package to install.
function(maxinfo_require pkg debian)
  find_package(${pkg} ${ARGN} QUIET)
  if(NOT ${pkg}_FOUND)
    message(FATAL_ERROR "maxinfo needs ${pkg}: install the Debian package '${debian}' "
                        "(or run: sudo bash scripts/setup.sh)")
  endif()
endfunction()

maxinfo_require(Eigen3 libeigen3-dev 3.4 NO_MODULE)
maxinfo_require(NLopt libnlopt-cxx-dev)
maxinfo_require(yaml-cpp libyaml-cpp-dev)
maxinfo_require(nlohmann_json nlohmann-json3-dev)
maxinfo_require(CLI11 libcli11-dev)
find_package(Threads REQUIRED)
# deep/ alone needs MuJoCo and libtorch; -DMAXINFO_WITH_DEEP=OFF builds the rest without them.
if(MAXINFO_WITH_DEEP)
  # MuJoCo's imported target hard-codes /usr/include/libqhull_r/ (libqhull-dev) and its config
  # calls find_dependency(OpenGL); check qhull first so the failure names the right package.
  if(NOT EXISTS /usr/include/libqhull_r/libqhull_r.h)
    message(FATAL_ERROR "maxinfo needs the qhull headers that MuJoCo's CMake config references: "
                        "install the Debian package 'libqhull-dev' (or run: sudo bash scripts/setup.sh)")
  endif()
  maxinfo_require(mujoco libmujoco-dev 2.2)
  # libtorch's config sets TORCH_LIBRARIES and TORCH_INCLUDE_DIRS (used as SYSTEM includes by
  # deep/nets so its headers' warnings do not trip -Werror); it expects OpenBLAS at run time.
  maxinfo_require(Torch libtorch-dev 1.13)
  # maxinfo_require is a function, so the variables above stayed in its scope; now that Torch is
  # known to be there, find it again here to define them for deep/nets.
  find_package(Torch 1.13 REQUIRED QUIET)
endif()
if(MAXINFO_BUILD_TESTS)
  maxinfo_require(GTest libgtest-dev)
endif()
if(MAXINFO_BUILD_BENCHMARKS)
  maxinfo_require(benchmark libbenchmark-dev)
endif()

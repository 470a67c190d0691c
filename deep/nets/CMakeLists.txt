# maxinfo::deep_nets: the learning pieces (MLP, tanh-Gaussian actor, twin critic,
# replay buffer, running normalisers, batched dynamics ensemble) on libtorch. A library of its own
# so that maxinfo::deep (the environments) never pays libtorch's compile time.
maxinfo_add_module(deep_nets COMPONENT deep
  SOURCES device.cpp mlp.cpp tanh_gaussian_actor.cpp twin_critic.cpp critic_ensemble.cpp
          replay_buffer.cpp
          running_normalizer.cpp ensemble.cpp fused_adam.cpp gemm.cpp
  PUBLIC maxinfo::core Eigen3::Eigen ${TORCH_LIBRARIES})
# libtorch's headers warn under -Wall -Wextra -Wpedantic; as SYSTEM includes they cannot break the
# -Werror build, while our own code keeps every warning.
target_include_directories(maxinfo_deep_nets SYSTEM PUBLIC "$<BUILD_INTERFACE:${TORCH_INCLUDE_DIRS}>")
# libtorch's umbrella header costs ~20 s in every unit that includes it: the deep libraries share
# one precompiled copy (deep_agents, deep_train and experiments_deep reuse this one). gcc refuses
# that copy in an executable's units (their -fPIE differs from the libraries' -fPIC), so the
# executables with libtorch units share a second one, built by an object library compiled as
# they are: maxinfo_use_torch_pch(TARGET).
option(MAXINFO_TORCH_PCH "Precompile <torch/torch.h> once for the deep libraries" ON)
if(MAXINFO_TORCH_PCH)
  target_precompile_headers(maxinfo_deep_nets PRIVATE <torch/torch.h>)
  add_library(maxinfo_torch_pch_executables OBJECT torch_pch_anchor.cpp)
  target_link_libraries(maxinfo_torch_pch_executables PRIVATE maxinfo_deep_nets)
  if(CMAKE_POSITION_INDEPENDENT_CODE)
    set_target_properties(maxinfo_torch_pch_executables PROPERTIES POSITION_INDEPENDENT_CODE OFF)
    target_compile_options(maxinfo_torch_pch_executables PRIVATE ${CMAKE_CXX_COMPILE_OPTIONS_PIE})
  endif()
  target_precompile_headers(maxinfo_torch_pch_executables PRIVATE <torch/torch.h>)
endif()
# Makes an executable's units use the executables' precompiled <torch/torch.h> (no-op without
# MAXINFO_TORCH_PCH); a unit listed in SKIP (one without libtorch) is compiled without it.
function(maxinfo_use_torch_pch target)
  cmake_parse_arguments(PCH "" "" "SKIP" ${ARGN})
  if(MAXINFO_TORCH_PCH)
    target_precompile_headers(${target} REUSE_FROM maxinfo_torch_pch_executables)
    if(PCH_SKIP)
      set_source_files_properties(${PCH_SKIP} PROPERTIES SKIP_PRECOMPILE_HEADERS ON)
    endif()
  endif()
endfunction()

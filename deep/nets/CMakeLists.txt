# maxinfo::deep_nets: the learning pieces (MLP, tanh-Gaussian actor, twin critic,
# replay buffer, running normalisers, batched dynamics ensemble) on libtorch. A library of its own
# so that maxinfo::deep (the environments) never pays libtorch's compile time.
maxinfo_add_module(deep_nets COMPONENT deep
  SOURCES device.cpp mlp.cpp tanh_gaussian_actor.cpp twin_critic.cpp replay_buffer.cpp
          running_normalizer.cpp ensemble.cpp fused_adam.cpp gemm.cpp
  PUBLIC maxinfo::core Eigen3::Eigen ${TORCH_LIBRARIES})
# libtorch's headers warn under -Wall -Wextra -Wpedantic; as SYSTEM includes they cannot break the
# -Werror build, while our own code keeps every warning.
target_include_directories(maxinfo_deep_nets SYSTEM PUBLIC "$<BUILD_INTERFACE:${TORCH_INCLUDE_DIRS}>")
# libtorch's umbrella header costs ~20 s in every unit that includes it: the deep libraries share
# one precompiled copy (deep_agents, deep_train and experiments_deep reuse this one; executables
# cannot, their -fPIE differs from the libraries' -fPIC).
option(MAXINFO_TORCH_PCH "Precompile <torch/torch.h> once for the deep libraries" ON)
if(MAXINFO_TORCH_PCH)
  target_precompile_headers(maxinfo_deep_nets PRIVATE <torch/torch.h>)
endif()

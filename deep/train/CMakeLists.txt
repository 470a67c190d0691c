# maxinfo::deep_train: the environment loop of `maxinfo deep train` (evaluation, logs,
# checkpoints, resume).
maxinfo_add_module(deep_train COMPONENT deep
  SOURCES trainer.cpp
  PUBLIC maxinfo::deep_agents maxinfo::deep)
if(MAXINFO_TORCH_PCH)
  target_precompile_headers(maxinfo_deep_train REUSE_FROM maxinfo_deep_nets)
endif()

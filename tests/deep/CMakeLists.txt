# test_deep (label deep): environments, wrappers, dm_control's tolerance, MuJoCo tasks.
maxinfo_add_test(test_deep LABEL deep
  SOURCES test_rewards.cpp test_environment.cpp test_mujoco_tasks.cpp test_render.cpp
          test_humanoid_task.cpp test_quadruped_task.cpp test_finger_hopper_walker.cpp
  LIBS maxinfo::deep GTest::gmock)
target_compile_definitions(test_deep PRIVATE
  MAXINFO_TEST_ASSET_DIR="${PROJECT_SOURCE_DIR}/deep/assets")
# test_deep_nets (label deep): libtorch networks, replay buffer, normalisers, dynamics ensemble.
maxinfo_add_test(test_deep_nets LABEL deep SERIAL_TESTS "DeepNetsSignals.*"
  SOURCES test_deep_nets_actor_critic.cpp test_deep_nets_buffers.cpp test_deep_nets_ensemble.cpp
          test_deep_nets_gemm.cpp test_deep_nets_signals.cpp test_deep_nets_critic_ensemble.cpp
  LIBS maxinfo::deep_nets)
maxinfo_use_torch_pch(test_deep_nets)
# test_deep_agents (label deep): the agents, the trainer, checkpoints and resume.
maxinfo_add_test(test_deep_agents LABEL deep
  SOURCES test_deep_agents.cpp test_deep_bonuses.cpp test_deep_learners.cpp
          ${PROJECT_SOURCE_DIR}/tests/cli/squared_action_bonus.cpp
  LIBS maxinfo::deep_train GTest::gmock)
maxinfo_use_torch_pch(test_deep_agents)
# deep_experiments (label slow, not in CI): the docs/deep.md experiments end to end (~70 min).
add_test(NAME deep_experiments
  COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/deep_experiments.sh $<TARGET_FILE:maxinfo>
          ${PROJECT_BINARY_DIR}/deep-experiments)
set_tests_properties(deep_experiments PROPERTIES LABELS slow TIMEOUT 10800)

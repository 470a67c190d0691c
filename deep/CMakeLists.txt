# maxinfo::deep: environments (classic control and dm_control-style MuJoCo tasks) so far.
maxinfo_add_module(deep
  SOURCES envs/environment.cpp envs/rewards.cpp envs/classic_control.cpp envs/mujoco_env.cpp
          envs/dm_control_tasks.cpp envs/registry.cpp
  PUBLIC maxinfo::core Eigen3::Eigen mujoco::mujoco)
# Where the tasks' default MJCF files live (tests and the binary read them from the source tree).
set(MAXINFO_ASSET_DIR "${CMAKE_CURRENT_SOURCE_DIR}/assets" CACHE PATH "Folder of deep/assets MJCF files")
target_compile_definitions(maxinfo_deep PRIVATE MAXINFO_ASSET_DIR="${MAXINFO_ASSET_DIR}")
# maxinfo::deep_nets (libtorch) lives in its own library so the environments stay torch-free.
add_subdirectory(nets)
add_subdirectory(agents)
add_subdirectory(train)

# maxinfo::deep: environments (classic control and dm_control-style MuJoCo tasks) so far.
maxinfo_add_module(deep COMPONENT deep
  SOURCES envs/environment.cpp envs/rewards.cpp envs/classic_control.cpp envs/mujoco_env.cpp
          envs/dm_control_tasks.cpp envs/humanoid.cpp envs/quadruped.cpp
          envs/registry.cpp render/offscreen_renderer.cpp
          render/video_writer.cpp render/episode_recorder.cpp
  PUBLIC maxinfo::core Eigen3::Eigen mujoco::mujoco)
# The tasks' default MJCF files: found at run time in share/maxinfo/assets beside or above the
# library or program (asset_dir(), deep/envs/mujoco_env.hpp), so the build tree gets a copy too.
file(GLOB MAXINFO_ASSETS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/assets/*.xml)
foreach(asset ${MAXINFO_ASSETS})
  get_filename_component(asset_name ${asset} NAME)
  configure_file(${asset} ${PROJECT_BINARY_DIR}/share/maxinfo/assets/${asset_name} COPYONLY)
endforeach()
install(FILES ${MAXINFO_ASSETS} DESTINATION ${CMAKE_INSTALL_DATADIR}/maxinfo/assets COMPONENT deep)
maxinfo_install_headers(deep deep)
target_link_libraries(maxinfo_deep PRIVATE ${CMAKE_DL_LIBS})
# maxinfo::deep_nets (libtorch) lives in its own library so the environments stay torch-free.
add_subdirectory(nets)
add_subdirectory(agents)
add_subdirectory(train)

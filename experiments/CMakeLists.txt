# Everything but the deep commands: no libtorch, so `maxinfo` starts in milliseconds.
add_library(maxinfo_experiments STATIC common.cpp plot.cpp cmd_gp.cpp gp_options.cpp cmd_list.cpp key_tables.cpp
  bandit_report.cpp cmd_bandit.cpp cmd_compare.cpp cmd_plot.cpp
  cmd_tabular.cpp deep_report.cpp deep_handoff.cpp sweep_file.cpp sweep_plan.cpp sweep_cell.cpp
  sweep_report.cpp sweep_aggregate.cpp score_normalisation.cpp slurm.cpp cmd_sweep.cpp)
target_include_directories(maxinfo_experiments PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(maxinfo_experiments PUBLIC maxinfo::core maxinfo::gp maxinfo::bandits maxinfo::tabular CLI11::CLI11)
# Whether maxinfo-deep is built beside maxinfo (MAXINFO_WITH_DEEP): without it the deep commands
# say so instead of looking for it.
target_compile_definitions(maxinfo_experiments PRIVATE
  MAXINFO_DEEP_BUILT=$<IF:$<BOOL:${MAXINFO_WITH_DEEP}>,1,0>)

add_executable(maxinfo main.cpp)
target_compile_definitions(maxinfo PRIVATE MAXINFO_WITH_DEEP=0)
target_link_libraries(maxinfo PRIVATE maxinfo_experiments)
set_target_properties(maxinfo PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
install(TARGETS maxinfo RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT cli)

if(MAXINFO_WITH_DEEP)
  add_library(maxinfo_experiments_deep STATIC cmd_deep.cpp deep_list.cpp deep_compare_model.cpp)
  target_link_libraries(maxinfo_experiments_deep PUBLIC maxinfo_experiments maxinfo::deep_train)
  if(MAXINFO_TORCH_PCH)
    target_precompile_headers(maxinfo_experiments_deep REUSE_FROM maxinfo_deep_nets)
  endif()
  # maxinfo-deep: the whole CLI. maxinfo: the same without libtorch (0.8 s and 166 MB to load);
  # `maxinfo deep ...`, `maxinfo list envs|agents` and deep compares exec maxinfo-deep beside it.
  add_executable(maxinfo-deep main.cpp)
  target_compile_definitions(maxinfo-deep PRIVATE MAXINFO_WITH_DEEP=1)
  target_link_libraries(maxinfo-deep PRIVATE maxinfo_experiments_deep)
  set_target_properties(maxinfo-deep PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
  install(TARGETS maxinfo-deep RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT cli)
  # `all` builds both; the target maxinfo alone does not build maxinfo-deep (the demo runs a
  # bandit and compiles no libtorch unit), and a deep command then says which target to build.
endif()

add_library(maxinfo_experiments STATIC common.cpp plot.cpp cmd_gp.cpp cmd_list.cpp
  bandit_report.cpp cmd_bandit.cpp cmd_compare.cpp cmd_plot.cpp
  cmd_tabular.cpp cmd_deep.cpp deep_report.cpp)
target_include_directories(maxinfo_experiments PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(maxinfo_experiments PUBLIC maxinfo::core maxinfo::gp maxinfo::bandits maxinfo::tabular maxinfo::deep_train CLI11::CLI11)

add_executable(maxinfo main.cpp)
target_link_libraries(maxinfo PRIVATE maxinfo_experiments)
set_target_properties(maxinfo PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

add_library(maxinfo_experiments STATIC common.cpp plot.cpp cmd_gp.cpp cmd_list.cpp)
target_include_directories(maxinfo_experiments PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(maxinfo_experiments PUBLIC maxinfo::core maxinfo::gp CLI11::CLI11)

add_executable(maxinfo main.cpp)
target_link_libraries(maxinfo PRIVATE maxinfo_experiments)
set_target_properties(maxinfo PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

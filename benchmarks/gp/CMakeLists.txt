add_executable(bench_gp bench_gp.cpp)
target_link_libraries(bench_gp PRIVATE maxinfo::gp benchmark::benchmark)
set_target_properties(bench_gp PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/benchmarks)

add_executable(bench_tabular bench_tabular.cpp)
target_link_libraries(bench_tabular PRIVATE maxinfo::tabular benchmark::benchmark)
set_target_properties(bench_tabular PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/benchmarks)

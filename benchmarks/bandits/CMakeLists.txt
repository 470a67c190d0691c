add_executable(bench_bandits bench_bandits.cpp)
target_link_libraries(bench_bandits PRIVATE maxinfo::bandits benchmark::benchmark)
set_target_properties(bench_bandits PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/benchmarks)

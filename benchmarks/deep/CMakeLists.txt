add_executable(bench_deep bench_deep.cpp)
target_link_libraries(bench_deep PRIVATE maxinfo::deep_agents maxinfo::deep benchmark::benchmark)
maxinfo_use_torch_pch(bench_deep)
set_target_properties(bench_deep PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/benchmarks)

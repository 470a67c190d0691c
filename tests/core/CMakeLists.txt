maxinfo_add_test(test_core LABEL unit
  SOURCES test_rng.cpp test_schedule.cpp test_config.cpp test_run_folder.cpp test_progress.cpp
          test_csv.cpp test_parallel.cpp test_temperature.cpp test_statistics.cpp test_options.cpp
          test_option_schema.cpp test_score_aggregates.cpp
  LIBS maxinfo::core GTest::gmock)
# Stop signals in a binary of their own: each test installs the process's handlers.
maxinfo_add_test(test_signals LABEL unit SERIAL SOURCES test_signals.cpp LIBS maxinfo::core)
# How a registration in a static library survives linking (core/registry.hpp): the same file in a
# library linked whole and in one linked plainly; test_registry.cpp finds the first entry only.
add_library(registry_fixture STATIC registry_fixture.cpp)
target_link_libraries(registry_fixture PUBLIC maxinfo::core)
foreach(how whole plain)
  add_library(registry_entry_${how} STATIC registry_static_entries.cpp)
  target_link_libraries(registry_entry_${how} PRIVATE registry_fixture)
endforeach()
target_compile_definitions(registry_entry_whole PRIVATE REGISTRY_ENTRY_NAME="linked-whole")
target_compile_definitions(registry_entry_plain PRIVATE REGISTRY_ENTRY_NAME="linked-plainly")
target_sources(test_core PRIVATE test_registry.cpp)
target_link_libraries(test_core PRIVATE registry_fixture
                      "$<LINK_LIBRARY:WHOLE_ARCHIVE,registry_entry_whole>" registry_entry_plain)

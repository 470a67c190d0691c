maxinfo_add_test(test_core LABEL unit
  SOURCES test_rng.cpp test_schedule.cpp test_config.cpp test_run_folder.cpp test_progress.cpp
          test_csv.cpp test_parallel.cpp test_temperature.cpp test_statistics.cpp test_options.cpp
  LIBS maxinfo::core GTest::gmock)
# Stop signals in a binary of their own: each test installs the process's handlers.
maxinfo_add_test(test_signals LABEL unit SERIAL SOURCES test_signals.cpp LIBS maxinfo::core)

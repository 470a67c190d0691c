maxinfo_add_module(core
  SOURCES error.cpp rng.cpp ziggurat.cpp schedule.cpp config.cpp run_folder.cpp progress.cpp csv.cpp
          temperature.cpp numeric_text.cpp statistics.cpp checksum.cpp signals.cpp files.cpp
  PUBLIC yaml-cpp nlohmann_json::nlohmann_json Threads::Threads)
target_compile_definitions(maxinfo_core PRIVATE
  MAXINFO_VERSION="${PROJECT_VERSION}" MAXINFO_GIT_COMMIT="${MAXINFO_GIT_COMMIT}")

add_library(maxinfo_core
  error.cpp
  rng.cpp
  schedule.cpp
  config.cpp
  run_folder.cpp
  progress.cpp
  csv.cpp
  temperature.cpp
  numeric_text.cpp
)
add_library(maxinfo::core ALIAS maxinfo_core)
target_include_directories(maxinfo_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(maxinfo_core PUBLIC yaml-cpp nlohmann_json::nlohmann_json Threads::Threads)
target_compile_definitions(maxinfo_core PRIVATE
  MAXINFO_VERSION="${PROJECT_VERSION}" MAXINFO_GIT_COMMIT="${MAXINFO_GIT_COMMIT}")

maxinfo_add_module(core COMPONENT core
  SOURCES error.cpp rng.cpp ziggurat.cpp schedule.cpp config.cpp registry.cpp run_folder.cpp progress.cpp csv.cpp
          temperature.cpp options.cpp option_schema.cpp numeric_text.cpp statistics.cpp score_aggregates.cpp checksum.cpp signals.cpp files.cpp
  PUBLIC yaml-cpp nlohmann_json::nlohmann_json Threads::Threads)
# Only run_folder.cpp reads the version and commit: a new commit recompiles that one file.
set_source_files_properties(run_folder.cpp PROPERTIES COMPILE_DEFINITIONS
  "MAXINFO_VERSION=\"${PROJECT_VERSION}\";MAXINFO_GIT_COMMIT=\"${MAXINFO_GIT_COMMIT}\"")
# Eigen's heap and member alignment is part of the ABI: a translation unit built with AVX
# over-aligns its blocks by hand (32 bytes) while an SSE-only one uses plain malloc (16), so a
# consumer built with other -m flags than these libraries would free one kind as the other.
# Fixing both at 32 for everything that links maxinfo makes every ISA agree (docs/library.md).
target_compile_definitions(maxinfo_core PUBLIC EIGEN_MAX_ALIGN_BYTES=32 EIGEN_MAX_STATIC_ALIGN_BYTES=32)
maxinfo_install_headers(core core)

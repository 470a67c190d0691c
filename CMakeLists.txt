cmake_minimum_required(VERSION 3.25)
project(maxinfo VERSION 0.1.0 DESCRIPTION "Exploration by information-gain maximisation" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(MAXINFO_BUILD_TESTS "Build the GoogleTest suite" ON)
option(MAXINFO_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(MAXINFO_WERROR "Treat warnings as errors" OFF)
option(MAXINFO_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(MAXINFO_FUZZ "Build the libFuzzer targets of fuzz/ (clang; ASan + UBSan)" OFF)

include(cmake/Dependencies.cmake)

add_compile_options(-Wall -Wextra -Wpedantic)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # g++ 12 reports false positives inside Eigen's AVX-512 kernels and std::string at -O3.
  add_compile_options(-Wno-maybe-uninitialized -Wno-restrict)
endif()
if(MAXINFO_WERROR)
  add_compile_options(-Werror)
endif()
if(MAXINFO_SANITIZE)
  # -fno-sanitize-recover: a UBSan finding aborts the test (and fails CI) instead of printing on.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(MAXINFO_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "MAXINFO_FUZZ needs clang's libFuzzer: configure with the 'fuzz' preset "
                        "(CMAKE_CXX_COMPILER=clang++; Debian packages clang, libclang-rt-14-dev)")
  endif()
  # Every module is coverage-instrumented; fuzz/ links libFuzzer's main (-fsanitize=fuzzer).
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# The commit that built this binary, recorded in every run's meta.json.
execute_process(COMMAND git rev-parse --short=12 HEAD WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                OUTPUT_VARIABLE MAXINFO_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE
                ERROR_QUIET RESULT_VARIABLE _git_rc)
if(NOT _git_rc EQUAL 0 OR MAXINFO_GIT_COMMIT STREQUAL "")
  set(MAXINFO_GIT_COMMIT "unknown")
endif()

# maxinfo_add_module(NAME SOURCES ... [PUBLIC libs...] [PRIVATE libs...]): the library
# maxinfo_NAME with alias maxinfo::NAME, headers included from the repository root.
function(maxinfo_add_module name)
  cmake_parse_arguments(M "" "" "SOURCES;PUBLIC;PRIVATE" ${ARGN})
  add_library(maxinfo_${name} ${M_SOURCES})
  add_library(maxinfo::${name} ALIAS maxinfo_${name})
  target_include_directories(maxinfo_${name} PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(maxinfo_${name} PUBLIC ${M_PUBLIC} PRIVATE ${M_PRIVATE})
endfunction()

add_subdirectory(core)
add_subdirectory(gp)
add_subdirectory(tabular)
add_subdirectory(bandits)
add_subdirectory(deep)
add_subdirectory(experiments)

if(MAXINFO_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(MAXINFO_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
if(MAXINFO_FUZZ)
  add_subdirectory(fuzz)
endif()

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
option(MAXINFO_WITH_DEEP "Build deep/ and the deep commands (needs libtorch and MuJoCo)" ON)
option(MAXINFO_PYTHON "Build the Python module (pybind11; Debian pybind11-dev, python3-numpy)" OFF)
if(MAXINFO_PYTHON)
  # The static libraries are linked into the Python extension, a shared object.
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()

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

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# Every header is included as "maxinfo/<module>/..." (the installed layout), never as a generic
# "core/..." that could collide with a consumer's own folders. In the build tree that prefix is
# a folder of links to the module folders.
set(MAXINFO_BUILD_INCLUDE_DIR "${PROJECT_BINARY_DIR}/include")
file(MAKE_DIRECTORY "${MAXINFO_BUILD_INCLUDE_DIR}/maxinfo")
foreach(m core gp bandits tabular deep)
  if(NOT EXISTS "${MAXINFO_BUILD_INCLUDE_DIR}/maxinfo/${m}")
    file(CREATE_LINK "${PROJECT_SOURCE_DIR}/${m}" "${MAXINFO_BUILD_INCLUDE_DIR}/maxinfo/${m}" SYMBOLIC)
  endif()
endforeach()

# maxinfo_add_module(NAME COMPONENT C SOURCES ... [PUBLIC libs...] [PRIVATE libs...]): the
# library maxinfo_NAME with alias maxinfo::NAME, installed in the export set of component C
# (core gp bandits tabular deep), its headers under include/maxinfo/.
function(maxinfo_add_module name)
  cmake_parse_arguments(M "" "COMPONENT" "SOURCES;PUBLIC;PRIVATE" ${ARGN})
  add_library(maxinfo_${name} ${M_SOURCES})
  add_library(maxinfo::${name} ALIAS maxinfo_${name})
  set_target_properties(maxinfo_${name} PROPERTIES EXPORT_NAME ${name})
  target_include_directories(maxinfo_${name} PUBLIC $<BUILD_INTERFACE:${MAXINFO_BUILD_INCLUDE_DIR}>
                                                    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(maxinfo_${name} PUBLIC ${M_PUBLIC} PRIVATE ${M_PRIVATE})
  install(TARGETS maxinfo_${name} EXPORT maxinfo-${M_COMPONENT}-targets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT ${M_COMPONENT}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT ${M_COMPONENT})
endfunction()

# maxinfo_install_headers(FOLDER): FOLDER's headers (recursively) under include/maxinfo/FOLDER.
function(maxinfo_install_headers folder component)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${folder}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/maxinfo/${folder}
          COMPONENT ${component} FILES_MATCHING PATTERN "*.hpp" PATTERN "assets" EXCLUDE)
endfunction()

add_subdirectory(core)
add_subdirectory(gp)
add_subdirectory(tabular)
add_subdirectory(bandits)
if(MAXINFO_WITH_DEEP)
  add_subdirectory(deep)
endif()
add_subdirectory(experiments)
if(MAXINFO_PYTHON)
  add_subdirectory(python)
endif()
include(cmake/Package.cmake)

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

include(GoogleTest)

# maxinfo_add_test(NAME LABEL label [SERIAL] SOURCES ... LIBS ...): one GoogleTest binary,
# labelled for ctest. SERIAL: its tests time signals and kills against a reference run, so
# `ctest -j` runs none of them beside another test (RUN_SERIAL).
function(maxinfo_add_test name)
  cmake_parse_arguments(T "SERIAL" "LABEL" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  gtest_discover_tests(${name} PROPERTIES LABELS ${T_LABEL} RUN_SERIAL ${T_SERIAL}
                       DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(core)
add_subdirectory(gp)
add_subdirectory(bandits)
add_subdirectory(tabular)
add_subdirectory(cli)
if(MAXINFO_WITH_DEEP)
  add_subdirectory(deep)
  add_subdirectory(cluster)  # its sweeps include deep cells
endif()
if(MAXINFO_PYTHON)
  add_subdirectory(python)
endif()
# code.function_lengths (label unit): no function of experiments/ over 60 lines, except those
# listed in scripts/long_functions.txt at their present length (a list that only shrinks).
find_program(MAXINFO_PYTHON3 python3)
if(MAXINFO_PYTHON3)
  file(GLOB _cli_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/experiments/*.cpp)
  add_test(NAME code.function_lengths
           COMMAND ${MAXINFO_PYTHON3} ${PROJECT_SOURCE_DIR}/scripts/function_lengths.py --limit 60
                   --allow ${PROJECT_SOURCE_DIR}/scripts/long_functions.txt ${_cli_sources})
  set_tests_properties(code.function_lengths PROPERTIES LABELS unit)
endif()

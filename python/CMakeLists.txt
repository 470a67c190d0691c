# The Python module `maxinfo` (python/README.md): the package files of python/maxinfo and the
# extensions _maxinfo (gp, bandits, tabular) and, with deep/, _deep (libtorch: loaded only when
# maxinfo.deep is used). Importable from build/X/python and installed under
# lib/python3/dist-packages/maxinfo of the prefix.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  # Debian's interpreter, where python3-numpy, python3-pybind11 and python3-pytest live (a
  # pyenv or /usr/local python first on PATH would lack them).
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 CONFIG REQUIRED)
# tests/python runs pytest with the interpreter the module was built for.
set(MAXINFO_PYTHON_EXECUTABLE "${Python3_EXECUTABLE}" CACHE INTERNAL "")

set(MAXINFO_PYTHON_DIR "${PROJECT_BINARY_DIR}/python/maxinfo")
set(MAXINFO_PYTHON_INSTALL_DIR "${CMAKE_INSTALL_LIBDIR}/python3/dist-packages/maxinfo")
if(CMAKE_INSTALL_LIBDIR MATCHES "^lib/")
  set(MAXINFO_PYTHON_INSTALL_DIR "lib/python3/dist-packages/maxinfo")
endif()

pybind11_add_module(_maxinfo MODULE NO_EXTRAS src/module.cpp src/convert.cpp src/gp.cpp src/bandits.cpp
                    src/tabular.cpp)
target_link_libraries(_maxinfo PRIVATE maxinfo::gp maxinfo::bandits maxinfo::tabular)
set_target_properties(_maxinfo PROPERTIES LIBRARY_OUTPUT_DIRECTORY "${MAXINFO_PYTHON_DIR}")
install(TARGETS _maxinfo LIBRARY DESTINATION ${MAXINFO_PYTHON_INSTALL_DIR} COMPONENT python)

if(MAXINFO_WITH_DEEP)
  pybind11_add_module(_deep MODULE NO_EXTRAS src/deep.cpp src/convert.cpp)
  target_link_libraries(_deep PRIVATE maxinfo::deep_train)
  set_target_properties(_deep PROPERTIES LIBRARY_OUTPUT_DIRECTORY "${MAXINFO_PYTHON_DIR}")
  install(TARGETS _deep LIBRARY DESTINATION ${MAXINFO_PYTHON_INSTALL_DIR} COMPONENT python)
endif()

# The pure-Python files, copied into the build tree whenever they change.
file(GLOB MAXINFO_PY_FILES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/maxinfo/*.py")
set(_copied)
foreach(f ${MAXINFO_PY_FILES})
  get_filename_component(name ${f} NAME)
  add_custom_command(OUTPUT "${MAXINFO_PYTHON_DIR}/${name}"
                     COMMAND ${CMAKE_COMMAND} -E copy_if_different ${f} "${MAXINFO_PYTHON_DIR}/${name}"
                     DEPENDS ${f})
  list(APPEND _copied "${MAXINFO_PYTHON_DIR}/${name}")
endforeach()
add_custom_target(maxinfo_python_files ALL DEPENDS ${_copied})
add_dependencies(_maxinfo maxinfo_python_files)
install(FILES ${MAXINFO_PY_FILES} DESTINATION ${MAXINFO_PYTHON_INSTALL_DIR} COMPONENT python)

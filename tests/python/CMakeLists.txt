# The pytest suite of the Python module (label python): the module from the build tree, the CLI
# binaries beside it for the tests that compare numbers with `maxinfo`.
set(_env "PYTHONPATH=${PROJECT_BINARY_DIR}/python" "MAXINFO_BINARY=$<TARGET_FILE:maxinfo>"
         "PYTHONDONTWRITEBYTECODE=1")
if(MAXINFO_WITH_DEEP)
  list(APPEND _env "MAXINFO_DEEP_BINARY=$<TARGET_FILE:maxinfo-deep>"
                   "MAXINFO_ASSET_DIR=${PROJECT_BINARY_DIR}/share/maxinfo/assets")
endif()
add_test(NAME python.pytest
         COMMAND ${MAXINFO_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}
         WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(python.pytest PROPERTIES LABELS python ENVIRONMENT "${_env}" TIMEOUT 900)

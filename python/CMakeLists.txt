# The Python module `lfgen` (pybind11), built for Debian's /usr/bin/python3 (the python3 first
# on PATH may be another interpreter without Debian's numpy).
set(PYTHON_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python for the lfgen module")
set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python for the lfgen module")
find_package(pybind11 CONFIG REQUIRED)
pybind11_add_module(lfgen_python lfgen_module.cc)
set_target_properties(lfgen_python PROPERTIES OUTPUT_NAME lfgen
                      LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python)
target_link_libraries(lfgen_python PRIVATE lfgen)
if(LFGEN_BUILD_TESTS)
  add_test(NAME python_tests
           COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python_tests PROPERTIES
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;LFGEN_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endif()

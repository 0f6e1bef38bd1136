# The Python package `lfgen`, built for Debian's /usr/bin/python3 (the python3 first on PATH may
# be another interpreter without Debian's numpy): two pybind11 extensions (core/) and the
# pure-Python Gymnasium layer (lfgen/). The build assembles the package in build/python/lfgen, so
# that `sys.path.insert(0, "build/python"); import lfgen` works; `cmake --install` puts it into
# LFGEN_PYTHON_INSTALL_DIR (default: the interpreter's site-packages under the install prefix),
# and `pip install .` (setup.py) runs this build.
#   lfgen._lfgen     envs, spaces, the spec's values, LF_Gen, transfer: lfgen::domains and
#                    lfgen::curriculum, no libtorch (imported by `import lfgen`)
#   lfgen._lfgen_rl  train, optimize, experiment, fidelity: lfgen::experiment and libtorch
#                    (imported on their first use; libtorch alone takes about 2 s to load)
set(PYTHON_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python for the lfgen module")
set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python for the lfgen module")
find_package(pybind11 CONFIG REQUIRED)
set(package_dir ${PROJECT_BINARY_DIR}/python/lfgen)
set(core ${CMAKE_CURRENT_SOURCE_DIR}/core)
pybind11_add_module(lfgen_python ${core}/module.cc ${core}/convert.cc ${core}/actions.cc
                    ${core}/env_bindings.cc ${core}/value_bindings.cc ${core}/py_env.cc)
set_target_properties(lfgen_python PROPERTIES OUTPUT_NAME _lfgen LIBRARY_OUTPUT_DIRECTORY ${package_dir})
target_link_libraries(lfgen_python PRIVATE lfgen_domains lfgen_curriculum)
pybind11_add_module(lfgen_python_rl ${core}/rl_module.cc ${core}/convert.cc
                    ${core}/pipeline_bindings.cc ${core}/py_env.cc)
set_target_properties(lfgen_python_rl PROPERTIES OUTPUT_NAME _lfgen_rl
                      LIBRARY_OUTPUT_DIRECTORY ${package_dir})
# The top of the layers (lfgen::experiment and everything below it).
target_link_libraries(lfgen_python_rl PRIVATE lfgen)
if(TARGET lfgen_rl)
  # train, optimize and experiment need the RL agents; without them they raise lfgen.Error.
  target_compile_definitions(lfgen_python_rl PRIVATE LFGEN_WITH_TORCH=1)
endif()
# Building lfgen_python builds the whole package (setup.py builds that target).
add_dependencies(lfgen_python lfgen_python_rl)

# The pure-Python files (and the extension's type stubs), copied next to the extension at every
# build.
file(GLOB py_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/lfgen/*.py
     ${CMAKE_CURRENT_SOURCE_DIR}/lfgen/*.pyi ${CMAKE_CURRENT_SOURCE_DIR}/lfgen/py.typed)
set(py_outs)
foreach(src ${py_srcs})
  get_filename_component(name ${src} NAME)
  add_custom_command(OUTPUT ${package_dir}/${name} COMMAND ${CMAKE_COMMAND} -E copy ${src} ${package_dir}/${name}
                     DEPENDS ${src} VERBATIM)
  list(APPEND py_outs ${package_dir}/${name})
endforeach()
add_custom_target(lfgen_python_files ALL DEPENDS ${py_outs})
add_dependencies(lfgen_python lfgen_python_files)

# Install: the package into site-packages under the install prefix, at the interpreter's own
# purelib path relative to its data prefix (Debian: lib/python3.X/dist-packages, which is on
# /usr/bin/python3's sys.path for the prefix /usr/local).
if(NOT DEFINED LFGEN_PYTHON_INSTALL_DIR)
  execute_process(
    COMMAND ${Python_EXECUTABLE} -c
      "import os, sysconfig; print(os.path.relpath(sysconfig.get_path('purelib'), sysconfig.get_path('data')))"
    OUTPUT_VARIABLE purelib OUTPUT_STRIP_TRAILING_WHITESPACE)
  set(LFGEN_PYTHON_INSTALL_DIR ${purelib} CACHE STRING
      "where cmake --install puts the Python package (relative: under the prefix)")
endif()
install(TARGETS lfgen_python lfgen_python_rl LIBRARY DESTINATION ${LFGEN_PYTHON_INSTALL_DIR}/lfgen COMPONENT python)
install(FILES ${py_srcs} DESTINATION ${LFGEN_PYTHON_INSTALL_DIR}/lfgen COMPONENT python)

if(LFGEN_BUILD_TESTS)
  add_test(NAME python_tests
           COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python_tests PROPERTIES
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;LFGEN_SOURCE_DIR=${PROJECT_SOURCE_DIR};LFGEN_CLI=$<TARGET_FILE:lfgen_cli>;LFGEN_BUILD_DIR=${PROJECT_BINARY_DIR}")
  # The package installed by cmake --install and by pip, imported from outside the trees.
  add_test(NAME python_install
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install_check.sh ${PROJECT_BINARY_DIR}
                   ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/python_install_check cmake pip)
  set_tests_properties(python_install PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE)
endif()

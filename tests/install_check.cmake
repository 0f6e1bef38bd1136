# Installs lfgen into WORK_DIR/prefix and builds and runs a consumer project against it.
file(REMOVE_RECURSE ${WORK_DIR})
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${WORK_DIR}/prefix
                RESULT_VARIABLE rc OUTPUT_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "cmake --install failed")
endif()
foreach(f bin/lfgen include/lfgen/oomdp/spec.h include/lfgen/lfgen/lf_gen.h
          include/lfgen/rl/train.h include/lfgen/experiment/runner.h
          share/lfgen/specs/crafter/crafter.yaml lib/cmake/lfgen/lfgenConfig.cmake)
  if(NOT EXISTS ${WORK_DIR}/prefix/${f})
    message(FATAL_ERROR "not installed: ${f}")
  endif()
endforeach()
# Only public headers: no test helper, no header that includes libtorch's.
file(GLOB_RECURSE installed RELATIVE ${WORK_DIR}/prefix/include ${WORK_DIR}/prefix/include/*)
foreach(h ${installed})
  if(h MATCHES "_test|test_util|suite_cases|/cli/|nets\\.h$")
    message(FATAL_ERROR "not a public header, but installed: ${h}")
  endif()
  file(STRINGS ${WORK_DIR}/prefix/include/${h} torch REGEX "#include <torch/")
  if(torch)
    message(FATAL_ERROR "an installed header includes libtorch's: ${h}")
  endif()
endforeach()
execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE_DIR} -B ${WORK_DIR}/build
                        -DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix -DCMAKE_BUILD_TYPE=Release
                        -DLFGEN_INCLUDE_ROOT=${WORK_DIR}/prefix/include
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "configuring the consumer with find_package(lfgen) failed")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build ${WORK_DIR}/build -j 2 RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "building the consumer against the installed lfgen failed")
endif()
execute_process(COMMAND ${WORK_DIR}/build/consumer ${WORK_DIR}/prefix/share/lfgen/specs/crafter/crafter.yaml
                RESULT_VARIABLE rc OUTPUT_VARIABLE out)
if(NOT rc EQUAL 0 OR NOT out MATCHES "arena.width=12" OR NOT out MATCHES "trained_steps=512 ")
  message(FATAL_ERROR "the consumer did not run as expected: ${out}")
endif()
message(STATUS "consumer printed: ${out}")

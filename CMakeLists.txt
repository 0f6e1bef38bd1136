cmake_minimum_required(VERSION 3.20)
project(lfgen VERSION 0.1.0 LANGUAGES CXX)

# lfgen: OOMDP spec model, LF_Gen (the paper's Algorithm 1), affine mappings, the reference
# domains at both fidelities, RL agents, curriculum search and the paper's experiment.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

string(COMPARE EQUAL "${CMAKE_SOURCE_DIR}" "${PROJECT_SOURCE_DIR}" LFGEN_TOP_LEVEL)
option(LFGEN_BUILD_TESTS "Build lfgen's tests" ${LFGEN_TOP_LEVEL})
option(LFGEN_BUILD_BENCH "Build lfgen's benchmarks" ${LFGEN_TOP_LEVEL})
option(LFGEN_WITH_TORCH "Build the RL agents (libtorch)" ON)
# libFuzzer targets (fuzz/): clang only; `make fuzz` configures a separate build for them.
option(LFGEN_FUZZ "Build the libFuzzer targets in fuzz/ (needs clang++)" OFF)
if(LFGEN_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "LFGEN_FUZZ needs clang: configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  # Everything is instrumented for coverage and checked by ASan and UBSan; the targets link the
  # libFuzzer driver (fuzz/CMakeLists.txt).
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
# `make test-asan`: the whole build under AddressSanitizer and UndefinedBehaviorSanitizer (gcc or
# clang). An error of either stops the program (-fno-sanitize-recover), so that ctest sees it.
option(LFGEN_SANITIZE "Build with -fsanitize=address,undefined" OFF)
if(LFGEN_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# `make test-tsan`: ThreadSanitizer over the tests that run threads (parallel_for, the search and
# the experiment with two jobs). libtorch is not instrumented: its own threads are off (one intra-op
# thread, rl/config.h), and what lfgen's threads share is lfgen's code, which is.
option(LFGEN_TSAN "Build with -fsanitize=thread" OFF)
if(LFGEN_TSAN)
  if(LFGEN_SANITIZE)
    message(FATAL_ERROR "LFGEN_TSAN and LFGEN_SANITIZE cannot be combined: use two build folders")
  endif()
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

find_package(nlohmann_json 3.10 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)

# The core library: everything that does not need libtorch.
add_library(lfgen)
add_library(lfgen::lfgen ALIAS lfgen)
target_include_directories(lfgen PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/lfgen>)
target_link_libraries(lfgen PUBLIC nlohmann_json::nlohmann_json
                            PRIVATE yaml-cpp fmt::fmt PkgConfig::CAIRO)
target_compile_options(lfgen PRIVATE -Wall -Wextra)

if(LFGEN_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()

# lfgen_test(NAME SOURCES... [LIBS ...]): one gtest binary, each test case a ctest entry.
function(lfgen_test name)
  if(NOT LFGEN_BUILD_TESTS)
    return()
  endif()
  cmake_parse_arguments(T "" "" "LIBS" ${ARGN})
  add_executable(${name} ${T_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE lfgen ${T_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE LFGEN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST
                       PROPERTIES ENVIRONMENT "LFGEN_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endfunction()

# lfgen_folder([TARGET lib] [TEST_LIBS ...]): the folder's *.cc (not *_test.cc) go into `lib`
# (default lfgen); its *_test.cc form one test binary named after the folder.
function(lfgen_folder)
  cmake_parse_arguments(F "" "TARGET" "TEST_LIBS" ${ARGN})
  if(NOT F_TARGET)
    set(F_TARGET lfgen)
  endif()
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
  file(GLOB tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
  if(tests)
    list(REMOVE_ITEM srcs ${tests})
  endif()
  if(srcs)
    target_sources(${F_TARGET} PRIVATE ${srcs})
  endif()
  if(tests)
    file(RELATIVE_PATH rel ${PROJECT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
    string(REPLACE "/" "_" tname "${rel}")
    lfgen_test(${tname}_test ${tests} LIBS ${F_TARGET} ${F_TEST_LIBS})
  endif()
endfunction()

add_subdirectory(src/base)
add_subdirectory(src/oomdp)
add_subdirectory(src/lfgen)
add_subdirectory(src/env)
add_subdirectory(src/domains)
add_subdirectory(src/curriculum)
if(LFGEN_WITH_TORCH)
  add_subdirectory(src/rl)
endif()
add_subdirectory(src/experiment)
add_subdirectory(src/cli)
option(LFGEN_BUILD_PYTHON "Build the Python module (pybind11)" ON)
if(LFGEN_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(LFGEN_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(LFGEN_BUILD_TESTS OR LFGEN_FUZZ)
  add_subdirectory(fuzz)
endif()
if(LFGEN_BUILD_BENCH)
  add_subdirectory(bench)
endif()

# Install: library, public headers, CLI, specs and an exported CMake package.
install(TARGETS lfgen EXPORT lfgenTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY src/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/lfgen
        FILES_MATCHING PATTERN "*.h" PATTERN "cli" EXCLUDE PATTERN "*_test*" EXCLUDE)
install(DIRECTORY src/domains/ DESTINATION ${CMAKE_INSTALL_DATADIR}/lfgen/specs
        FILES_MATCHING PATTERN "*.yaml" PATTERN "*.xml")
install(EXPORT lfgenTargets NAMESPACE lfgen:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/lfgen)
configure_package_config_file(cmake/lfgenConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/lfgenConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/lfgen)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/lfgenConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/lfgenConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/lfgenConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/lfgen)

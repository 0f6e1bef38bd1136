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

# One static library per layer, each linking only the layers below it, so that the linker
# refuses a call that runs back up (README, "Layers"; tests/layering also checks the includes):
#   lfgen::core        base, oomdp, lfgen (spec model, LF_Gen, mappings)
#   lfgen::env         env interface, spaces, VecEnv, registry, canvas         -> core
#   lfgen::domains     the built-in domains, registered at static init (MuJoCo) -> env
#   lfgen::curriculum  task space, beam search, schema transfer, baselines       -> env
#   lfgen::rl          agents, trainer, evaluation (libtorch)                   -> env
#   lfgen::experiment  the trainer behind the search, the experiment, metrics  -> rl, curriculum,
#                                                                                 domains
# The CLI and the Python module link lfgen::experiment; lfgen::lfgen is every layer built.
function(lfgen_layer_defaults target)
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/lfgen>)
  target_compile_options(${target} PRIVATE -Wall -Wextra)
  set_property(GLOBAL APPEND PROPERTY LFGEN_LAYER_TARGETS ${target})
endfunction()

# lfgen_layer(<name> DEPS <targets>...): the static library lfgen_<name>, exported as
# lfgen::<name>; the folder's sources are added by lfgen_folder(TARGET lfgen_<name>).
function(lfgen_layer name)
  cmake_parse_arguments(L "" "" "DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(lfgen_${name} STATIC)
  add_library(lfgen::${name} ALIAS lfgen_${name})
  set_target_properties(lfgen_${name} PROPERTIES EXPORT_NAME ${name})
  lfgen_layer_defaults(lfgen_${name})
  target_link_libraries(lfgen_${name} PUBLIC ${L_DEPS} PRIVATE ${L_PRIVATE_DEPS})
endfunction()

# lfgen_domain(<folder> [NAMESPACE ns]): a domain's library lfgen_domain_<folder> over lfgen::env,
# built from src/domains/<folder>; its register_envs(env::Registry&) lives in
# lfgen::domains::<ns> (default: the folder's name).
function(lfgen_domain folder)
  cmake_parse_arguments(D "" "NAMESPACE" "" ${ARGN})
  if(NOT D_NAMESPACE)
    set(D_NAMESPACE ${folder})
  endif()
  lfgen_layer(domain_${folder} DEPS lfgen_env PRIVATE_DEPS fmt::fmt)
  set_property(GLOBAL APPEND PROPERTY LFGEN_DOMAINS "${folder}:${D_NAMESPACE}")
  add_subdirectory(${folder})
endfunction()

lfgen_layer(core DEPS nlohmann_json::nlohmann_json PRIVATE_DEPS yaml-cpp fmt::fmt)
lfgen_layer(env DEPS lfgen_core PRIVATE_DEPS fmt::fmt PkgConfig::CAIRO)
lfgen_layer(curriculum DEPS lfgen_env PRIVATE_DEPS fmt::fmt)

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
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE LFGEN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST
                       PROPERTIES ENVIRONMENT "LFGEN_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endfunction()

# lfgen_folder(TARGET lib [TEST_LIBS ...]): the folder's *.cc (not *_test.cc) go into the layer
# library `lib`; its *_test.cc form one test binary named after the folder, linking `lib` and
# TEST_LIBS (tests may use the layers above their own: the env tests run the domains' envs).
function(lfgen_folder)
  cmake_parse_arguments(F "" "TARGET" "TEST_LIBS" ${ARGN})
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
  add_subdirectory(src/experiment)
endif()

# lfgen::lfgen: every layer that is built (a consumer that wants it all links this).
add_library(lfgen INTERFACE)
add_library(lfgen::lfgen ALIAS lfgen)
set_target_properties(lfgen PROPERTIES EXPORT_NAME lfgen)
if(TARGET lfgen_experiment)
  target_link_libraries(lfgen INTERFACE lfgen_experiment)
else()
  target_link_libraries(lfgen INTERFACE lfgen_domains lfgen_curriculum)
endif()
set_property(GLOBAL APPEND PROPERTY LFGEN_LAYER_TARGETS lfgen)
add_subdirectory(tests/layering)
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

# Install: every layer's library (exported as lfgen::<layer>), the public headers as
# <lfgen/<layer folder>/...> (also reachable as "<layer folder>/..."), the CLI, the specs and a
# CMake package. Not installed: tests' helpers, the CLI's sources, and rl/nets.h (libtorch's
# modules; no installed header includes libtorch), experiment/config_yaml.h (the configs' YAML
# checks: yaml-cpp stays private).
get_property(layer_targets GLOBAL PROPERTY LFGEN_LAYER_TARGETS)
install(TARGETS ${layer_targets} EXPORT lfgenTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
set(lfgen_installed_layers base oomdp lfgen env domains curriculum)
if(LFGEN_WITH_TORCH)
  list(APPEND lfgen_installed_layers rl experiment)
endif()
foreach(folder ${lfgen_installed_layers})
  install(DIRECTORY src/${folder}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/lfgen/${folder}
          FILES_MATCHING PATTERN "*.h" PATTERN "*_test*" EXCLUDE PATTERN "test_util.h" EXCLUDE
          PATTERN "suite_cases.h" EXCLUDE PATTERN "nets.h" EXCLUDE PATTERN "config_yaml.h" EXCLUDE
          PATTERN "yaml_reader.h" EXCLUDE PATTERN "lf_dynamics_reader.h" EXCLUDE
          PATTERN "lf_dynamics_sections.h" EXCLUDE PATTERN "config_fields.h" EXCLUDE
          PATTERN "spec_relations.h" EXCLUDE)
endforeach()
install(DIRECTORY src/domains/ DESTINATION ${CMAKE_INSTALL_DATADIR}/lfgen/specs
        FILES_MATCHING PATTERN "*.yaml" PATTERN "*.xml")
install(EXPORT lfgenTargets NAMESPACE lfgen:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/lfgen)
set(LFGEN_CONFIG_WITH_TORCH ${LFGEN_WITH_TORCH})
configure_package_config_file(cmake/lfgenConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/lfgenConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/lfgen)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/lfgenConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/lfgenConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/lfgenConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/lfgen)

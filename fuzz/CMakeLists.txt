# Fuzz targets (fuzz/README.md). One file per target, *_fuzz.cc. The torch-free readers of the
# layers above the domains (rl's agent configs and the algorithm registry, checkpoint framing, the
# experiment config) are compiled here once, so that no target needs libtorch (the fuzz build has
# no rl layer: its registry is built with LFGEN_NO_AGENTS, entries without factories).
file(GLOB fuzz_targets CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_fuzz.cc)
if(NOT LFGEN_FUZZ AND NOT LFGEN_BUILD_TESTS)
  return()
endif()
# The registry's entries and field tables (NAME_config.cc), without the agents' factories.
file(GLOB rl_configs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/rl/*_config.cc)
add_library(lfgen_fuzz_rl OBJECT ${PROJECT_SOURCE_DIR}/src/rl/config.cc
                                 ${PROJECT_SOURCE_DIR}/src/rl/checkpoint.cc
                                 ${PROJECT_SOURCE_DIR}/src/rl/algorithms.cc ${rl_configs}
                                 ${PROJECT_SOURCE_DIR}/src/experiment/config_yaml.cc
                                 ${PROJECT_SOURCE_DIR}/src/experiment/experiment_config.cc
                                 ${PROJECT_SOURCE_DIR}/src/experiment/stage_config.cc)
target_compile_definitions(lfgen_fuzz_rl PRIVATE LFGEN_NO_AGENTS=1)
target_link_libraries(lfgen_fuzz_rl PUBLIC lfgen_domains lfgen_curriculum yaml-cpp fmt::fmt)

if(LFGEN_FUZZ)
  # One libFuzzer binary per target: fuzz_spec, fuzz_task, ...; `fuzz_all` builds them all.
  add_custom_target(fuzz_all)
  foreach(src ${fuzz_targets})
    get_filename_component(stem ${src} NAME_WE)
    string(REGEX REPLACE "_fuzz$" "" target ${stem})
    add_executable(fuzz_${target} ${src})
    target_include_directories(fuzz_${target} PRIVATE ${PROJECT_SOURCE_DIR})
    target_compile_definitions(fuzz_${target} PRIVATE LFGEN_LIBFUZZER=1
                               LFGEN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    target_link_libraries(fuzz_${target} PRIVATE lfgen_fuzz_rl yaml-cpp fmt::fmt)
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
    add_dependencies(fuzz_all fuzz_${target})
  endforeach()
endif()

# Every target on its regression inputs and seeds, with the normal compiler (ctest).
lfgen_test(fuzz_regression_test ${fuzz_targets} ${CMAKE_CURRENT_SOURCE_DIR}/regression_test.cc
           LIBS lfgen_fuzz_rl yaml-cpp fmt::fmt)
if(TARGET fuzz_regression_test)
  target_include_directories(fuzz_regression_test PRIVATE ${PROJECT_SOURCE_DIR})
endif()

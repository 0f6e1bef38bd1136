# Tests that exercise the installed artefacts: the CLI as a user runs it, and the CMake package.
lfgen_test(cli_test cli/cli_test.cc cli/declared_cli_test.cc cli/run_cli.cc LIBS lfgen_core)
if(TARGET cli_test)
  target_compile_definitions(cli_test PRIVATE LFGEN_CLI="$<TARGET_FILE:lfgen_cli>")
  add_dependencies(cli_test lfgen_cli)
  if(LFGEN_WITH_TORCH)
    target_compile_definitions(cli_test PRIVATE LFGEN_WITH_TORCH=1)
  endif()
endif()

# Run folders at the command line: each command refuses another's folder; read-only read-back.
if(LFGEN_WITH_TORCH)
  lfgen_test(cli_run_folder_test cli/run_folder_cli_test.cc cli/run_cli.cc)
  if(TARGET cli_run_folder_test)
    target_compile_definitions(cli_run_folder_test PRIVATE LFGEN_CLI="$<TARGET_FILE:lfgen_cli>")
    add_dependencies(cli_run_folder_test lfgen_cli)
  endif()
endif()

# cmake --install into a temporary prefix, then build a consumer with find_package(lfgen).
add_test(NAME install_and_find_package
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR}
                 -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/install_consumer
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install_check
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/install_check.cmake)
set_tests_properties(install_and_find_package PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE)

# The training pipeline end to end (needs the RL agents): determinism across jobs, MPI ranks,
# and resuming after a kill.
if(LFGEN_WITH_TORCH)
  foreach(check optimize_jobs train_resume optimize_resume experiment_mpi experiment_jobs
                experiment_resume experiment_race experiment_teacher experiment_evaluation
                fidelity_resume fidelity_calibrate
                concurrent_writers declared_domain)
    add_test(NAME pipeline_${check}
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/pipeline_check.sh $<TARGET_FILE:lfgen_cli>
                     ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/pipeline_${check} ${check})
    # Under ThreadSanitizer (make test-tsan) the CLI runs 5-10 times slower.
    if(LFGEN_TSAN)
      set_tests_properties(pipeline_${check} PROPERTIES TIMEOUT 3600 LABELS pipeline)
    else()
      set_tests_properties(pipeline_${check} PROPERTIES TIMEOUT 900 LABELS pipeline)
    endif()
  endforeach()
endif()

# The documentation: every sh and python block of README.md and docs/*.md run as written (small
# budgets where a block is marked, tests/docs/run_code_blocks.py), and every relative link and
# anchor resolved.
if(LFGEN_BUILD_PYTHON)
  add_test(NAME docs_code_blocks
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/docs/run_code_blocks.py
                   --source ${PROJECT_SOURCE_DIR} --build ${PROJECT_BINARY_DIR})
  set_tests_properties(docs_code_blocks PROPERTIES TIMEOUT 1800)
endif()
add_test(NAME docs_links
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/docs/check_links.py ${PROJECT_SOURCE_DIR})

file(GLOB cli_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
if(NOT LFGEN_WITH_TORCH)
  # Subcommands that train agents need lfgen_rl.
  list(REMOVE_ITEM cli_srcs ${CMAKE_CURRENT_SOURCE_DIR}/train.cc ${CMAKE_CURRENT_SOURCE_DIR}/optimize.cc
       ${CMAKE_CURRENT_SOURCE_DIR}/experiment.cc ${CMAKE_CURRENT_SOURCE_DIR}/mpi_comm.cc
       ${CMAKE_CURRENT_SOURCE_DIR}/fidelity.cc ${CMAKE_CURRENT_SOURCE_DIR}/render_video.cc)
endif()
add_executable(lfgen_cli ${cli_srcs})
set_target_properties(lfgen_cli PROPERTIES OUTPUT_NAME lfgen RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
# The top of the layers: lfgen (lfgen::experiment and all below it; without libtorch the domains
# and the curriculum layer).
target_link_libraries(lfgen_cli PRIVATE lfgen CLI11::CLI11 fmt::fmt)
target_compile_definitions(lfgen_cli PRIVATE LFGEN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(LFGEN_WITH_TORCH)
  find_package(MPI REQUIRED COMPONENTS CXX)
  target_link_libraries(lfgen_cli PRIVATE MPI::MPI_CXX)
  target_compile_definitions(lfgen_cli PRIVATE LFGEN_WITH_TORCH=1)
endif()
install(TARGETS lfgen_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES ${PROJECT_SOURCE_DIR}/tools/plot.py DESTINATION ${CMAKE_INSTALL_DATADIR}/lfgen)

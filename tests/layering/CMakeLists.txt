# The layers' direction, checked twice (docs/architecture.md, "Layers"):
# - at link time, as part of the build: each layer's library linked whole into an empty program
#   with nothing but the layers it declares. A call into a layer above it is an undefined
#   reference, and the build fails naming it.
# - at test time (ctest layering_includes): no source includes a header of a layer above its
#   own (an inline function or a type would escape the linker's check).
get_property(layer_targets GLOBAL PROPERTY LFGEN_LAYER_TARGETS)
foreach(target ${layer_targets})
  get_target_property(type ${target} TYPE)
  if(NOT type STREQUAL "STATIC_LIBRARY")
    continue()
  endif()
  add_executable(layer_link_${target} ${CMAKE_CURRENT_SOURCE_DIR}/empty_main.cc)
  target_link_libraries(layer_link_${target} PRIVATE "$<LINK_LIBRARY:WHOLE_ARCHIVE,${target}>")
  set_target_properties(layer_link_${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY
                        ${CMAKE_CURRENT_BINARY_DIR})
endforeach()

if(LFGEN_BUILD_TESTS)
  add_test(NAME layering_includes
           COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR}/src
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/check_includes.cmake)
endif()

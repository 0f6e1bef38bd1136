# The pick-and-place domain. Its code is the only code that uses MuJoCo (Debian's libmujoco-dev):
# it is compiled here as an object library that alone sees MuJoCo's headers, its objects go into
# lfgen, and lfgen links MuJoCo privately. Debian's mujocoConfig.cmake names an include folder
# (libqhull_r) that the package does not install, so the header and library are found directly.
find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h REQUIRED)
find_library(MUJOCO_LIBRARY mujoco REQUIRED)

# panda.xml, embedded as a string so that an installed lfgen needs no file at run time.
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/panda.xml)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/panda.xml LFGEN_PANDA_XML)
configure_file(panda_xml.cc.in ${CMAKE_CURRENT_BINARY_DIR}/panda_xml.cc @ONLY)

file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
file(GLOB tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
list(REMOVE_ITEM srcs ${tests})
add_library(lfgen_pick_place OBJECT ${srcs} ${CMAKE_CURRENT_BINARY_DIR}/panda_xml.cc)
target_include_directories(lfgen_pick_place PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_include_directories(lfgen_pick_place SYSTEM PRIVATE ${MUJOCO_INCLUDE_DIR})
target_link_libraries(lfgen_pick_place PRIVATE nlohmann_json::nlohmann_json fmt::fmt)
target_compile_options(lfgen_pick_place PRIVATE -Wall -Wextra)
target_sources(lfgen PRIVATE $<TARGET_OBJECTS:lfgen_pick_place>)
target_link_libraries(lfgen PRIVATE ${MUJOCO_LIBRARY})

# MuJoCo's offscreen renderer for `lfgen render` needs an OpenGL context: EGL (Mesa's
# surfaceless platform works headless). Optional: without it the picture has the cairo views.
find_path(EGL_INCLUDE_DIR EGL/egl.h)
find_library(EGL_LIBRARY EGL)
if(EGL_INCLUDE_DIR AND EGL_LIBRARY)
  target_compile_definitions(lfgen_pick_place PRIVATE LFGEN_HAVE_EGL=1)
  target_include_directories(lfgen_pick_place SYSTEM PRIVATE ${EGL_INCLUDE_DIR})
  target_link_libraries(lfgen PRIVATE ${EGL_LIBRARY})
else()
  message(STATUS "lfgen: EGL not found; pictures of panda_pick_place will have no MuJoCo view")
endif()

# The tests count MuJoCo's own allocations, so they see its headers too.
if(tests AND LFGEN_BUILD_TESTS)
  lfgen_test(domains_pick_place_test ${tests} LIBS ${MUJOCO_LIBRARY})
  target_include_directories(domains_pick_place_test SYSTEM PRIVATE ${MUJOCO_INCLUDE_DIR})
endif()

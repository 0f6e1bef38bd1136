# The pick-and-place domain, lfgen_domain_pick_place: the only library that uses MuJoCo (Debian's
# libmujoco-dev), privately (no header of the domain includes MuJoCo's). Debian's
# mujocoConfig.cmake names an include folder (libqhull_r) that the package does not install, so
# the header and library are found directly.
find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h REQUIRED)
find_library(MUJOCO_LIBRARY mujoco REQUIRED)

# panda.xml, embedded as a string so that an installed lfgen needs no file at run time.
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/panda.xml)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/panda.xml LFGEN_PANDA_XML)
configure_file(panda_xml.cc.in ${CMAKE_CURRENT_BINARY_DIR}/panda_xml.cc @ONLY)

target_sources(lfgen_domain_pick_place PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/panda_xml.cc)
target_include_directories(lfgen_domain_pick_place SYSTEM PRIVATE ${MUJOCO_INCLUDE_DIR})
target_link_libraries(lfgen_domain_pick_place PRIVATE ${MUJOCO_LIBRARY})

# MuJoCo's offscreen renderer for `lfgen render` needs an OpenGL context: EGL (Mesa's
# surfaceless platform works headless). Optional: without it the picture has the cairo views.
find_path(EGL_INCLUDE_DIR EGL/egl.h)
find_library(EGL_LIBRARY EGL)
if(EGL_INCLUDE_DIR AND EGL_LIBRARY)
  target_compile_definitions(lfgen_domain_pick_place PRIVATE LFGEN_HAVE_EGL=1)
  target_include_directories(lfgen_domain_pick_place SYSTEM PRIVATE ${EGL_INCLUDE_DIR})
  target_link_libraries(lfgen_domain_pick_place PRIVATE ${EGL_LIBRARY})
else()
  message(STATUS "lfgen: EGL not found; pictures of panda_pick_place will have no MuJoCo view")
endif()

# The tests count MuJoCo's own allocations, so they see its headers too.
lfgen_folder(TARGET lfgen_domain_pick_place TEST_LIBS lfgen_domains ${MUJOCO_LIBRARY})
if(TARGET domains_pick_place_test)
  target_include_directories(domains_pick_place_test SYSTEM PRIVATE ${MUJOCO_INCLUDE_DIR})
endif()

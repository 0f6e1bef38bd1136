# A separate project that uses an installed lfgen, as a user's project would: the program links
# the layers it uses (lfgen::rl to train, lfgen::domains for the built-in envs), and one more
# source includes every installed header (they compile with lfgen's usage requirements alone:
# none needs libtorch's headers or a header that was not installed).
cmake_minimum_required(VERSION 3.20)
project(lfgen_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(lfgen REQUIRED)
add_executable(consumer main.cc)
target_link_libraries(consumer PRIVATE lfgen::rl lfgen::domains)

file(GLOB_RECURSE headers RELATIVE ${LFGEN_INCLUDE_ROOT} ${LFGEN_INCLUDE_ROOT}/lfgen/*.h)
set(text "")
foreach(h ${headers})
  string(APPEND text "#include <${h}>\n")
endforeach()
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/every_header.cc "${text}")
add_library(every_header OBJECT ${CMAKE_CURRENT_BINARY_DIR}/every_header.cc)
target_link_libraries(every_header PRIVATE lfgen::lfgen)

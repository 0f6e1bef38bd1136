# A separate project that uses an installed lfgen, as a user's project would.
cmake_minimum_required(VERSION 3.20)
project(lfgen_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(lfgen REQUIRED)
add_executable(consumer main.cc)
target_link_libraries(consumer PRIVATE lfgen::lfgen)

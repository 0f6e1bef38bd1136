# The RL agents need libtorch; they live in their own library so that the core builds quickly.
find_package(Torch REQUIRED)
add_library(lfgen_rl)
add_library(lfgen::rl ALIAS lfgen_rl)
target_link_libraries(lfgen_rl PUBLIC lfgen PRIVATE ${TORCH_LIBRARIES} fmt::fmt yaml-cpp)
target_compile_options(lfgen_rl PRIVATE -Wall -Wextra)
lfgen_folder(TARGET lfgen_rl)

# The rl layer: agents, trainer, evaluation, over lfgen::env. The only layer that sees libtorch
# (privately: no installed header includes it). Its tests train on the domains' envs.
find_package(Torch REQUIRED)
lfgen_layer(rl DEPS lfgen_env PRIVATE_DEPS ${TORCH_LIBRARIES} fmt::fmt yaml-cpp)
lfgen_folder(TARGET lfgen_rl TEST_LIBS lfgen_domains)

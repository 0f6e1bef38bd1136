lfgen_folder(TARGET lfgen_domain_crafter TEST_LIBS lfgen_domains)
# crafter_grid's fallback packing lives with the declared env, which shares it.
target_link_libraries(lfgen_domain_crafter PUBLIC lfgen_domain_declared)

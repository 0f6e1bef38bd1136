# declared_grid (lfgen_domain_declared): the env that runs a spec's lf_dynamics: declaration, and
# the grid packing it shares with crafter_grid. A declared domain is a spec and nothing else.
lfgen_folder(TARGET lfgen_domain_declared TEST_LIBS lfgen_domains)

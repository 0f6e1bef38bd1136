# declared_grid (lfgen_domain_declared): the env that runs a spec's lf_dynamics: declaration
# (read -> compile -> run: oomdp's reader, DeclaredProgram, DeclaredEnv). A declared domain is a
# spec and nothing else.
lfgen_folder(TARGET lfgen_domain_declared TEST_LIBS lfgen_domains)

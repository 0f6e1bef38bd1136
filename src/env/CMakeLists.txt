lfgen_folder(TARGET lfgen_env TEST_LIBS lfgen_domains)

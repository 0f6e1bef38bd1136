lfgen_folder(TARGET lfgen_core)

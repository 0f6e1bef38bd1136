lfgen_folder()

# One folder per domain; register.cc registers every built-in env.
lfgen_folder()
add_subdirectory(template)
add_subdirectory(crafter)
add_subdirectory(pick_place)

add_subdirectory(gp)

add_subdirectory(gp)
add_subdirectory(bandits)
add_subdirectory(tabular)
add_subdirectory(deep)

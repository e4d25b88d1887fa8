add_subdirectory(std)

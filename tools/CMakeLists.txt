add_subdirectory(zrak)

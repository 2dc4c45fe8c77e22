add_subdirectory(zrak)
add_subdirectory(zrak-import)  # the model importer process, beside zrak

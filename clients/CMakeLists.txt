add_subdirectory(sorterctl)

add_subdirectory(qplan)

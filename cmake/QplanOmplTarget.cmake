# qplan::ompl: OMPL as one imported target. Debian's OMPL 1.5 config only sets
# variables (OMPL_INCLUDE_DIRS, OMPL_LIBRARIES), and its link line also needs
# Boost libraries that libompl-dev does not pull in. Used by the build
# (QplanDependencies.cmake) and by the installed qplanConfig.cmake; the caller
# has found ompl and Boost (serialization filesystem system) first. No
# include_guard: imported targets are directory-scoped, so a second
# find_package(qplan) in another folder must define it again.
if(NOT TARGET qplan::ompl)
  add_library(qplan::ompl INTERFACE IMPORTED)
  set_target_properties(qplan::ompl PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${OMPL_INCLUDE_DIRS}"
    INTERFACE_LINK_LIBRARIES "${OMPL_LIBRARIES};Boost::serialization;Boost::filesystem;Boost::system")
endif()

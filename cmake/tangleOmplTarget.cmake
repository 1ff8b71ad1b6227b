# Debian's omplConfig (OMPL 1.5.2) gives variables, not a target, and forgets Boost in its
# link interface: wrap them in an imported ompl::ompl target. Included by the build and by the
# installed tangleConfig.cmake, after find_package(ompl).
if(NOT TARGET ompl::ompl)
  find_package(Boost REQUIRED COMPONENTS serialization filesystem system program_options)
  add_library(ompl::ompl INTERFACE IMPORTED)
  set(_tangle_ompl_includes ${OMPL_INCLUDE_DIRS})
  list(REMOVE_ITEM _tangle_ompl_includes /usr/include)  # a -isystem /usr/include breaks #include_next
  set_target_properties(ompl::ompl PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_tangle_ompl_includes}"
                                              INTERFACE_LINK_LIBRARIES "${OMPL_LIBRARIES};Boost::serialization;Boost::filesystem;Boost::system")
endif()

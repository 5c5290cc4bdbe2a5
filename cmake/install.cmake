# `cmake --install <build> --prefix P`: the public headers of every module, the libraries, the
# `tlmp` executable and the CMake package (P/lib/cmake/tlmp), so that another project can
#   find_package(tlmp 0.1 REQUIRED)
#   target_link_libraries(app PRIVATE tlmp::planning)
# (examples/consumer). Every installed path is relative to the prefix: the tree is relocatable.
include(CMakePackageConfigHelpers)

set(tlmp_modules core logic automata crosscheck abstraction planning hybrid verify)
set(tlmp_install_cmakedir ${CMAKE_INSTALL_LIBDIR}/cmake/tlmp)

foreach(module IN LISTS tlmp_modules)
  # The include/ trees only: core/internal (the JSON DOM) is private to the build.
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${module}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(TARGETS tlmp_${module} EXPORT tlmpTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
          RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endforeach()
# The opt-in Boost.Graph views (tlmp/automata/bgl.hpp): an interface target over
# tlmp::automata and Boost::headers.
install(TARGETS tlmp_automata_bgl EXPORT tlmpTargets)
install(TARGETS tlmp RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The targets keep their EXPORT_NAME under the namespace: tlmp_planning becomes tlmp::planning,
# the name the build tree's ALIAS already gives it.
install(EXPORT tlmpTargets NAMESPACE tlmp:: FILE tlmpTargets.cmake
        DESTINATION ${tlmp_install_cmakedir})

configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/tlmpConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/tlmpConfig.cmake
                              INSTALL_DESTINATION ${tlmp_install_cmakedir})
# SameMajorVersion: find_package(tlmp 0.1) accepts 0.1 and later 0.x, but not 1.0, where the
# public API is expected to change; AnyNewerVersion would accept any later major version too.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/tlmpConfigVersion.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/tlmpConfig.cmake ${PROJECT_BINARY_DIR}/tlmpConfigVersion.cmake
        DESTINATION ${tlmp_install_cmakedir})

# tlmp::planning — the product D' × B over the triangle FTS, optimal lassos, the feedback
# policy and the diagnosis of unsatisfiable tasks (paper Sec. V, Algorithms 1–2).
# Depends on tlmp::abstraction and tlmp::automata; no third-party type in its headers.
file(GLOB_RECURSE tlmp_planning_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(tlmp_planning ${tlmp_planning_sources})
add_library(tlmp::planning ALIAS tlmp_planning)
set_target_properties(tlmp_planning PROPERTIES EXPORT_NAME planning)
target_include_directories(tlmp_planning PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(tlmp_planning PUBLIC tlmp::abstraction tlmp::automata tlmp::logic
                      tlmp::core PRIVATE $<BUILD_INTERFACE:tlmp::options>)
target_compile_features(tlmp_planning PUBLIC cxx_std_20)

# tlmp::crosscheck — external LTL translators as tools (ltlcross's command templates, run
# through /bin/sh with a time-out) and the cross-check of translators: pairwise products of
# positive and negative automata, and the semantics oracle naming the wrong tool with a short
# witness word. Depends on tlmp::automata and tlmp::logic; POSIX processes (posix_spawn).
find_package(Threads REQUIRED)
file(GLOB_RECURSE tlmp_crosscheck_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(tlmp_crosscheck ${tlmp_crosscheck_sources})
add_library(tlmp::crosscheck ALIAS tlmp_crosscheck)
set_target_properties(tlmp_crosscheck PROPERTIES EXPORT_NAME crosscheck)
target_include_directories(tlmp_crosscheck PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(tlmp_crosscheck PUBLIC tlmp::automata tlmp::logic
                      PRIVATE Threads::Threads $<BUILD_INTERFACE:tlmp::options>)
target_compile_features(tlmp_crosscheck PUBLIC cxx_std_20)

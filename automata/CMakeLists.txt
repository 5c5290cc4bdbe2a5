# tlmp::automata — Büchi automata, the LTL→Büchi translator, emptiness, HOA / never-claim / DOT.
# Depends on tlmp::logic; Boost.Graph only inside .cpp files.
find_package(Boost 1.74 REQUIRED)
# The product search runs its cycle searches on several threads (SearchOptions::threads).
find_package(Threads REQUIRED)
file(GLOB_RECURSE tlmp_automata_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(tlmp_automata ${tlmp_automata_sources})
add_library(tlmp::automata ALIAS tlmp_automata)
set_target_properties(tlmp_automata PROPERTIES EXPORT_NAME automata)
target_include_directories(tlmp_automata PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# Boost.Graph is header-only: a program linking the (static) library needs nothing of it, so
# it stays out of the installed link interface. Threads is a real link dependency
# (tlmpConfig.cmake finds it).
target_link_libraries(tlmp_automata PUBLIC tlmp::logic tlmp::core
                      PRIVATE $<BUILD_INTERFACE:Boost::headers> Threads::Threads
                              $<BUILD_INTERFACE:tlmp::options>)
target_compile_features(tlmp_automata PUBLIC cxx_std_20)

# tlmp::automata — Büchi automata, the LTL→Büchi translator, emptiness, HOA / never-claim / DOT.
# Depends on tlmp::logic; no Boost (its own graph algorithms, graph.hpp and src/search/).
# The product search runs its cycle searches on several threads (SearchOptions::threads).
find_package(Threads REQUIRED)
file(GLOB_RECURSE tlmp_automata_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(tlmp_automata ${tlmp_automata_sources})
add_library(tlmp::automata ALIAS tlmp_automata)
set_target_properties(tlmp_automata PROPERTIES EXPORT_NAME automata)
target_include_directories(tlmp_automata PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# Threads is a real link dependency (tlmpConfig.cmake finds it).
target_link_libraries(tlmp_automata PUBLIC tlmp::logic tlmp::core
                      PRIVATE Threads::Threads $<BUILD_INTERFACE:tlmp::options>)
target_compile_features(tlmp_automata PUBLIC cxx_std_20)

# The opt-in Boost.Graph views (tlmp/automata/bgl.hpp, the only public header that includes
# Boost): a user who includes it links this target, or tlmp::automata and Boost::headers.
find_package(Boost 1.74 REQUIRED)
add_library(tlmp_automata_bgl INTERFACE)
add_library(tlmp::automata_bgl ALIAS tlmp_automata_bgl)
set_target_properties(tlmp_automata_bgl PROPERTIES EXPORT_NAME automata_bgl)
target_link_libraries(tlmp_automata_bgl INTERFACE tlmp::automata Boost::headers)

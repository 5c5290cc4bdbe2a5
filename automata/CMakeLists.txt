# tlmp::automata — Büchi automata, the LTL→Büchi translator, emptiness, HOA / never-claim / DOT.
# Depends on tlmp::logic; Boost.Graph only inside .cpp files.
find_package(Boost 1.74 REQUIRED)
# The product search runs its cycle searches on several threads (SearchOptions::threads).
find_package(Threads REQUIRED)
file(GLOB_RECURSE tlmp_automata_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(tlmp_automata ${tlmp_automata_sources})
add_library(tlmp::automata ALIAS tlmp_automata)
target_include_directories(tlmp_automata PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(tlmp_automata PUBLIC tlmp::logic tlmp::core PRIVATE Boost::headers Threads::Threads tlmp::options)
target_compile_features(tlmp_automata PUBLIC cxx_std_20)

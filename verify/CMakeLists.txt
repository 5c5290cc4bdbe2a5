# tlmp::verify — the bisimulation certificate of the triangle controllers, the continuous
# semantics of trajectories (paper Sec. IV-B) with spatial robustness, and the random
# verification campaigns. Depends on every module below it; CGAL only in src/signal.cpp (exact
# intersection of the trajectory with the region boundaries), SUNDIALS only through tlmp::hybrid.
find_package(CGAL 5.5 REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
file(GLOB_RECURSE tlmp_verify_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
if(NOT tlmp_verify_sources OR NOT TARGET tlmp::hybrid)
  return()  # the module is being written
endif()
add_library(tlmp_verify ${tlmp_verify_sources})
add_library(tlmp::verify ALIAS tlmp_verify)
target_include_directories(tlmp_verify PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(tlmp_verify PUBLIC tlmp::hybrid tlmp::planning tlmp::abstraction
                      tlmp::automata tlmp::logic tlmp::core
                      PRIVATE CGAL::CGAL nlohmann_json::nlohmann_json tlmp::options)
target_compile_features(tlmp_verify PUBLIC cxx_std_20)
target_compile_definitions(tlmp_verify PRIVATE CGAL_DEBUG)  # as tlmp::abstraction (see there)

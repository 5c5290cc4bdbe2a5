# tlmp::verify — the bisimulation certificate of the triangle controllers, the continuous
# semantics of trajectories (paper Sec. IV-B) with spatial robustness, and the random
# verification campaigns. Depends on every module below it; CGAL only in src/signal.cpp (exact
# intersection of the trajectory with the region boundaries), SUNDIALS only through tlmp::hybrid.
find_package(CGAL 5.5 REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
file(GLOB_RECURSE tlmp_verify_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(tlmp_verify ${tlmp_verify_sources})
add_library(tlmp::verify ALIAS tlmp_verify)
set_target_properties(tlmp_verify PROPERTIES EXPORT_NAME verify)
target_include_directories(tlmp_verify PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                              $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# As in tlmp::abstraction: CGAL stays in the installed link interface, the header-only JSON
# libraries do not.
target_link_libraries(tlmp_verify PUBLIC tlmp::hybrid tlmp::planning tlmp::abstraction
                      tlmp::automata tlmp::logic tlmp::core
                      PRIVATE $<BUILD_INTERFACE:tlmp::cgal_kernel> CGAL::CGAL
                              $<BUILD_INTERFACE:nlohmann_json::nlohmann_json> $<BUILD_INTERFACE:tlmp::options>)
target_compile_features(tlmp_verify PUBLIC cxx_std_20)

# tlmp::abstraction — world files, CGAL triangulation, the finite transition system, SVG.
# Eigen is public (points); CGAL and nlohmann-json only inside .cpp files.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(CGAL 5.5 REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
# tlmp::cgal_kernel — internal, not part of any public header: the CGAL kernels and point types
# (internal/tlmp/abstraction/cgal_kernel.hpp) shared by the CGAL translation units of this module
# and of tlmp::verify, which link it PRIVATE. CGAL's assertions stay on in Release (CGAL_DEBUG
# overrides NDEBUG): on some inputs Mesh_2 fails an assertion (docs/abstraction.md), which
# triangulate reports as a TriangulationError; compiled out, the same input would crash. Defined
# here for every translation unit that links this target, so that all CGAL code is compiled alike.
add_library(tlmp_cgal_kernel INTERFACE)
add_library(tlmp::cgal_kernel ALIAS tlmp_cgal_kernel)
target_include_directories(tlmp_cgal_kernel INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/internal)
target_link_libraries(tlmp_cgal_kernel INTERFACE CGAL::CGAL)
target_compile_definitions(tlmp_cgal_kernel INTERFACE CGAL_DEBUG)
file(GLOB_RECURSE tlmp_abstraction_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(tlmp_abstraction ${tlmp_abstraction_sources})
add_library(tlmp::abstraction ALIAS tlmp_abstraction)
set_target_properties(tlmp_abstraction PROPERTIES EXPORT_NAME abstraction)
target_include_directories(tlmp_abstraction PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                   $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# CGAL links GMP and MPFR (exact constructions), so a program linking the static library needs
# it (tlmpConfig.cmake finds it); nlohmann-json and the JSON DOM are header-only and stay out
# of the installed link interface.
target_link_libraries(tlmp_abstraction PUBLIC tlmp::logic tlmp::core Eigen3::Eigen
                      PRIVATE $<BUILD_INTERFACE:tlmp::cgal_kernel> CGAL::CGAL
                              $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>
                              $<BUILD_INTERFACE:tlmp::json_dom> $<BUILD_INTERFACE:tlmp::options>)
target_compile_features(tlmp_abstraction PUBLIC cxx_std_20)

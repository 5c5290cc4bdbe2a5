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
if(NOT tlmp_abstraction_sources)
  return()  # the module is being written
endif()
add_library(tlmp_abstraction ${tlmp_abstraction_sources})
add_library(tlmp::abstraction ALIAS tlmp_abstraction)
target_include_directories(tlmp_abstraction PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(tlmp_abstraction PUBLIC tlmp::logic tlmp::core Eigen3::Eigen
                      PRIVATE tlmp::cgal_kernel nlohmann_json::nlohmann_json tlmp::json_dom tlmp::options)
target_compile_features(tlmp_abstraction PUBLIC cxx_std_20)

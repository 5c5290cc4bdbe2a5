# tlmp::abstraction — world files, CGAL triangulation, the finite transition system, SVG.
# Eigen is public (points); CGAL and nlohmann-json only inside .cpp files.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(CGAL 5.5 REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
file(GLOB_RECURSE tlmp_abstraction_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
if(NOT tlmp_abstraction_sources)
  return()  # the module is being written
endif()
add_library(tlmp_abstraction ${tlmp_abstraction_sources})
add_library(tlmp::abstraction ALIAS tlmp_abstraction)
target_include_directories(tlmp_abstraction PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(tlmp_abstraction PUBLIC tlmp::logic tlmp::core Eigen3::Eigen
                      PRIVATE CGAL::CGAL nlohmann_json::nlohmann_json tlmp::json_dom tlmp::options)
target_compile_features(tlmp_abstraction PUBLIC cxx_std_20)
# CGAL's assertions stay on in Release (CGAL_DEBUG overrides NDEBUG): on some inputs Mesh_2
# fails an assertion (docs/abstraction.md), which triangulate reports as a TriangulationError;
# compiled out, the same input would crash. The verify module's CGAL file does the same, so
# that every CGAL translation unit is compiled alike.
target_compile_definitions(tlmp_abstraction PRIVATE CGAL_DEBUG)

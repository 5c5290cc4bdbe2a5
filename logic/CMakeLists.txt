# tlmp::logic — formulas, parser, printers, rewriting, semantics oracle, random formulas.
# Depends on the standard library only.
file(GLOB_RECURSE tlmp_logic_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(tlmp_logic ${tlmp_logic_sources})
add_library(tlmp::logic ALIAS tlmp_logic)
set_target_properties(tlmp_logic PROPERTIES EXPORT_NAME logic)
target_include_directories(tlmp_logic PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                             $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(tlmp_logic PUBLIC tlmp::core PRIVATE $<BUILD_INTERFACE:tlmp::options>)
target_compile_features(tlmp_logic PUBLIC cxx_std_20)

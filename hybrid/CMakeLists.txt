# tlmp::hybrid — certified triangle controllers, the SUNDIALS CVODE simulator with exact edge
# crossings, the open-loop controller (Algorithms 1–2) and the closed-loop supervisor
# (Algorithm 3) under an adversary, and the trajectory file TRAJ.json. SUNDIALS and nlohmann-json
# only inside .cpp files (SUNDIALS's libraries are in the static library's link interface:
# tlmpConfig.cmake finds them).
find_package(SUNDIALS 6.4 REQUIRED COMPONENTS cvode nvecserial sunmatrixdense sunlinsoldense)
find_package(nlohmann_json 3.11 REQUIRED)  # through tlmp::json_dom: reading TRAJ.json
file(GLOB_RECURSE tlmp_hybrid_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(tlmp_hybrid ${tlmp_hybrid_sources})
add_library(tlmp::hybrid ALIAS tlmp_hybrid)
set_target_properties(tlmp_hybrid PROPERTIES EXPORT_NAME hybrid)
target_include_directories(tlmp_hybrid PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                              $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(tlmp_hybrid PUBLIC tlmp::planning tlmp::abstraction tlmp::automata tlmp::core
                      PRIVATE SUNDIALS::cvode SUNDIALS::nvecserial SUNDIALS::sunmatrixdense
                              SUNDIALS::sunlinsoldense $<BUILD_INTERFACE:tlmp::json_dom>
                              $<BUILD_INTERFACE:tlmp::options>)
target_compile_features(tlmp_hybrid PUBLIC cxx_std_20)

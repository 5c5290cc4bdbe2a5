find_package(CLI11 2 REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
file(GLOB tlmp_cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(tlmp ${tlmp_cli_sources})
target_link_libraries(tlmp PRIVATE tlmp::verify tlmp::hybrid tlmp::planning tlmp::abstraction
                      tlmp::crosscheck tlmp::automata tlmp::logic CLI11::CLI11 nlohmann_json::nlohmann_json
                      $<BUILD_INTERFACE:tlmp::options>)
target_compile_definitions(tlmp PRIVATE TLMP_VERSION="${PROJECT_VERSION}")

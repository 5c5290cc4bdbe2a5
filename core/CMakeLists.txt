# tlmp::core — header-only vocabulary shared by every module (strong ids). Standard library only.
add_library(tlmp_core INTERFACE)
add_library(tlmp::core ALIAS tlmp_core)
set_target_properties(tlmp_core PROPERTIES EXPORT_NAME core)
target_include_directories(tlmp_core INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                               $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(tlmp_core INTERFACE cxx_std_20)

# tlmp::json_dom — internal, not part of any public header: the strict JSON reading (a SAX-built
# DOM with positions and duplicate-field checks) shared by the world and trajectory files.
# Linked PRIVATE by the modules that read JSON files, so nlohmann-json stays out of their APIs;
# as $<BUILD_INTERFACE:…>, because it is neither installed nor needed to link those modules.
find_package(nlohmann_json 3.11 REQUIRED)
add_library(tlmp_json_dom INTERFACE)
add_library(tlmp::json_dom ALIAS tlmp_json_dom)
target_include_directories(tlmp_json_dom INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/internal)
target_link_libraries(tlmp_json_dom INTERFACE nlohmann_json::nlohmann_json tlmp::core)

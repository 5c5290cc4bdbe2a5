find_package(Catch2 2 REQUIRED)
find_package(rapidcheck REQUIRED)
include(Catch)

# One precompiled header for the module tests: parsing Catch2 and RapidCheck costs about 2-4 s
# of each of their ~70 translation units, and CI builds them twice (test and asan presets).
# GCC rejects a stale or mismatched header loudly (-Winvalid-pch, an error under -Werror).
add_library(tlmp_test_pch OBJECT support/pch.cpp)
target_link_libraries(tlmp_test_pch PRIVATE Catch2::Catch2 rapidcheck rapidcheck_catch tlmp::options)
target_compile_definitions(tlmp_test_pch PRIVATE
  TLMP_BENCHMARKS_DIR="${PROJECT_SOURCE_DIR}/experiments/benchmarks"
  TLMP_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
target_precompile_headers(tlmp_test_pch PRIVATE
  <catch2/catch.hpp> <rapidcheck.h> <rapidcheck/catch.h>
  <algorithm> <cmath> <cstdint> <map> <optional> <set> <sstream> <string> <vector>)

# One test executable per source file, so that a module's tests build and fail independently:
# tests/<module>/<name>.cpp becomes test_<module>_<name>, registered test case by test case.
function(tlmp_add_module_tests module)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*.cpp)
  foreach(source IN LISTS sources)
    get_filename_component(name ${source} NAME_WE)
    set(target test_${module}_${name})
    add_executable(${target} ${source})
    target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_libraries(${target} PRIVATE tlmp::${module} ${ARGN} Catch2::Catch2WithMain
                          rapidcheck rapidcheck_catch tlmp::options)
    target_compile_definitions(${target} PRIVATE
      TLMP_BENCHMARKS_DIR="${PROJECT_SOURCE_DIR}/experiments/benchmarks"
      TLMP_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
    target_precompile_headers(${target} REUSE_FROM tlmp_test_pch)
    catch_discover_tests(${target} TEST_PREFIX "${module}/${name}: ")
  endforeach()
endfunction()

tlmp_add_module_tests(logic)
tlmp_add_module_tests(automata)
# Boost.Graph as the oracle of the hand-written graph algorithms (tlmp/automata/bgl.hpp).
target_link_libraries(test_automata_bgl_oracle PRIVATE tlmp::automata_bgl)
tlmp_add_module_tests(abstraction)
tlmp_add_module_tests(planning)
target_link_libraries(test_planning_bgl_oracle PRIVATE tlmp::automata_bgl)
tlmp_add_module_tests(hybrid)
tlmp_add_module_tests(verify)
tlmp_add_module_tests(campaign)  # experiments/campaign's CSV, shards and summary (tlmp::campaign)
tlmp_add_module_tests(plot)

# The command-line contract, run against the real binary.
find_package(nlohmann_json 3.11 REQUIRED)
add_executable(test_cli_contract cli/contract.cpp)
target_link_libraries(test_cli_contract PRIVATE Catch2::Catch2WithMain nlohmann_json::nlohmann_json tlmp::options)
target_include_directories(test_cli_contract PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(test_cli_contract PRIVATE TLMP_BINARY="$<TARGET_FILE:tlmp>")
add_dependencies(test_cli_contract tlmp)
catch_discover_tests(test_cli_contract TEST_PREFIX "cli: ")

# `tlmp triangulate` against the real binary (the abstraction module's command).
add_executable(test_cli_triangulate cli/triangulate.cpp)
target_link_libraries(test_cli_triangulate PRIVATE Catch2::Catch2WithMain nlohmann_json::nlohmann_json tlmp::options)
target_include_directories(test_cli_triangulate PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(test_cli_triangulate PRIVATE TLMP_BINARY="$<TARGET_FILE:tlmp>"
                           TLMP_WORLDS_DIR="${PROJECT_SOURCE_DIR}/experiments/worlds")
add_dependencies(test_cli_triangulate tlmp)
catch_discover_tests(test_cli_triangulate TEST_PREFIX "cli/triangulate: ")

# `tlmp plan` against the real binary (the planning module's command).
add_executable(test_cli_plan cli/plan.cpp)
target_link_libraries(test_cli_plan PRIVATE Catch2::Catch2WithMain nlohmann_json::nlohmann_json tlmp::options)
target_include_directories(test_cli_plan PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(test_cli_plan PRIVATE TLMP_BINARY="$<TARGET_FILE:tlmp>"
                           TLMP_WORLDS_DIR="${PROJECT_SOURCE_DIR}/experiments/worlds")
add_dependencies(test_cli_plan tlmp)
catch_discover_tests(test_cli_plan TEST_PREFIX "cli/plan: ")

# `tlmp simulate` against the real binary (the hybrid module's command).
add_executable(test_cli_simulate cli/simulate.cpp)
target_link_libraries(test_cli_simulate PRIVATE Catch2::Catch2WithMain nlohmann_json::nlohmann_json tlmp::options)
target_include_directories(test_cli_simulate PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(test_cli_simulate PRIVATE TLMP_BINARY="$<TARGET_FILE:tlmp>"
                           TLMP_WORLDS_DIR="${PROJECT_SOURCE_DIR}/experiments/worlds")
add_dependencies(test_cli_simulate tlmp)
catch_discover_tests(test_cli_simulate TEST_PREFIX "cli/simulate: ")

# `tlmp verify` and `tlmp check-controllers` against the real binary (the verify module's
# commands).
foreach(name IN ITEMS verify check_controllers)
  add_executable(test_cli_${name} cli/${name}.cpp)
  target_link_libraries(test_cli_${name} PRIVATE Catch2::Catch2WithMain nlohmann_json::nlohmann_json tlmp::options)
  target_include_directories(test_cli_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(test_cli_${name} PRIVATE TLMP_BINARY="$<TARGET_FILE:tlmp>"
                             TLMP_WORLDS_DIR="${PROJECT_SOURCE_DIR}/experiments/worlds")
  add_dependencies(test_cli_${name} tlmp)
  string(REPLACE "_" "-" command ${name})
  catch_discover_tests(test_cli_${name} TEST_PREFIX "cli/${command}: ")
endforeach()

# tlmp::crosscheck: tool runs and the checks, with the deliberately wrong tools of
# tests/crosscheck/tools (which call the tlmp binary for the automaton they then spoil).
tlmp_add_module_tests(crosscheck)
foreach(name IN ITEMS tool check)
  target_compile_definitions(test_crosscheck_${name} PRIVATE
    TLMP_CROSSCHECK_TOOLS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/crosscheck/tools"
    TLMP_BINARY="$<TARGET_FILE:tlmp>")
  add_dependencies(test_crosscheck_${name} tlmp)
endforeach()

# `tlmp crosscheck` and the external-translator options against the real binary.
add_executable(test_cli_crosscheck cli/crosscheck.cpp)
target_link_libraries(test_cli_crosscheck PRIVATE Catch2::Catch2WithMain nlohmann_json::nlohmann_json tlmp::options)
target_include_directories(test_cli_crosscheck PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(test_cli_crosscheck PRIVATE TLMP_BINARY="$<TARGET_FILE:tlmp>"
                           TLMP_CROSSCHECK_TOOLS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/crosscheck/tools")
add_dependencies(test_cli_crosscheck tlmp)
catch_discover_tests(test_cli_crosscheck TEST_PREFIX "cli/crosscheck: ")

# libFuzzer targets (docs/fuzzing.md). Configured only with -DTLMP_BUILD_FUZZERS=ON and clang; the
# top-level CMakeLists.txt instruments every library with -fsanitize=fuzzer-no-link,address,undefined.

add_executable(parse_fuzzer parse_fuzzer.cpp)
target_link_libraries(parse_fuzzer PRIVATE tlmp::logic tlmp::options)
# The fuzzer target alone links libFuzzer's driver (its main).
target_compile_options(parse_fuzzer PRIVATE -fsanitize=fuzzer)
target_link_options(parse_fuzzer PRIVATE -fsanitize=fuzzer)

# Seed corpus: one file per formula of the benchmark families, generated into the build tree
# (not committed). libFuzzer writes the inputs it finds into a separate directory.
file(GLOB tlmp_fuzz_benchmarks CONFIGURE_DEPENDS
     ${PROJECT_SOURCE_DIR}/experiments/benchmarks/ltl/*.ltl)
set(tlmp_fuzz_seeds ${CMAKE_CURRENT_BINARY_DIR}/seeds/parse)
add_custom_command(
  OUTPUT ${tlmp_fuzz_seeds}.stamp
  COMMAND ${CMAKE_COMMAND} -DOUTPUT_DIR=${tlmp_fuzz_seeds}
          "-DINPUTS=${tlmp_fuzz_benchmarks}" -DSTAMP=${tlmp_fuzz_seeds}.stamp -P ${CMAKE_CURRENT_SOURCE_DIR}/make_seeds.cmake
  DEPENDS ${tlmp_fuzz_benchmarks} ${CMAKE_CURRENT_SOURCE_DIR}/make_seeds.cmake
  COMMENT "Writing the parse_fuzzer seed corpus"
  VERBATIM)
add_custom_target(parse_fuzzer_seeds ALL DEPENDS ${tlmp_fuzz_seeds}.stamp)
add_dependencies(parse_fuzzer parse_fuzzer_seeds)

# A short run over the seeds and the crash regressions as a test: every input that ever broke
# the parser stays in regressions/ and must keep passing.
if(TLMP_BUILD_TESTS)
  add_test(NAME fuzz/parse_seeds
           COMMAND parse_fuzzer -runs=0 ${tlmp_fuzz_seeds} ${CMAKE_CURRENT_SOURCE_DIR}/regressions)
endif()

# The automaton readers' targets: read_hoa and read_never_claim, with the writers' round trips.
# Their seed corpora are committed (tests/fuzz/hoa_seeds, tests/fuzz/never_seeds: `spin -f` claims
# for benchmark formulas, their HOA conversions, and Spot's and LTL2BA's other shapes).
foreach(reader IN ITEMS hoa never)
  add_executable(${reader}_fuzzer ${reader}_fuzzer.cpp automaton_fuzz.hpp)
  target_link_libraries(${reader}_fuzzer PRIVATE tlmp::automata tlmp::options)
  target_compile_options(${reader}_fuzzer PRIVATE -fsanitize=fuzzer)
  target_link_options(${reader}_fuzzer PRIVATE -fsanitize=fuzzer)
  if(TLMP_BUILD_TESTS)
    add_test(NAME fuzz/${reader}_seeds
             COMMAND ${reader}_fuzzer -runs=0 ${CMAKE_CURRENT_SOURCE_DIR}/${reader}_seeds)
  endif()
endforeach()

# The world-file loader (abstraction/workspace.hpp): JSON syntax, structure and geometry.
find_package(nlohmann_json 3.11 REQUIRED)
add_executable(world_fuzzer world_fuzzer.cpp)
target_link_libraries(world_fuzzer PRIVATE tlmp::abstraction nlohmann_json::nlohmann_json tlmp::options)
target_compile_options(world_fuzzer PRIVATE -fsanitize=fuzzer)
target_link_options(world_fuzzer PRIVATE -fsanitize=fuzzer)
# UBSan's vptr check reports the downcasts in CGAL's arrangement iterators (used by the Boolean
# set operations of workspace/builder.cpp and the surface sweep of workspace/constraints.cpp), a
# known false positive (CGAL/cgal#9140, #5241): turn that one check off for those translation units.
set_source_files_properties(${PROJECT_SOURCE_DIR}/abstraction/src/workspace/builder.cpp
                            ${PROJECT_SOURCE_DIR}/abstraction/src/workspace/constraints.cpp
                            DIRECTORY ${PROJECT_SOURCE_DIR}/abstraction
                            PROPERTIES COMPILE_OPTIONS -fno-sanitize=vptr)
# Seeds: the example worlds themselves (experiments/worlds/*.json), read in place.
if(TLMP_BUILD_TESTS)
  add_test(NAME fuzz/world_seeds
           COMMAND world_fuzzer -runs=0 ${PROJECT_SOURCE_DIR}/experiments/worlds)
endif()

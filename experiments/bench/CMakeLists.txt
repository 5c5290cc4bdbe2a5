find_package(benchmark REQUIRED)
add_executable(bench_logic_parse bench_parse.cpp)
target_link_libraries(bench_logic_parse PRIVATE tlmp::logic benchmark::benchmark tlmp::options)
target_compile_definitions(bench_logic_parse PRIVATE
  TLMP_BENCHMARKS_DIR="${PROJECT_SOURCE_DIR}/experiments/benchmarks")

# Triangulation + FTS scaling (10^3 … 10^6 triangles): a driver printing a table, one child
# process per size so that each peak memory figure is its own.
add_executable(bench_triangulate bench_triangulate.cpp)
target_link_libraries(bench_triangulate PRIVATE tlmp::abstraction tlmp::options)
# The obstacles axis (--obstacles) runs the world generator built beside it.
add_dependencies(bench_triangulate make_world)

# Planning on the product D' x B: grids and random worlds of 10^2 … 10^6 triangles,
# four tasks, hops and length costs; a driver printing Markdown tables, one child process per
# case so that each peak memory figure is its own (docs/bench_plan.md).
add_executable(bench_plan bench_plan.cpp)
target_link_libraries(bench_plan PRIVATE tlmp::planning tlmp::options)

# The hand-written graph algorithms of automata/ beside Boost.Graph's (through
# tlmp/automata/bgl.hpp) on the 100 × 100 grid coverage product; --out writes the Markdown
# table (docs/results/bgl.md).
add_executable(bench_bgl bench_bgl.cpp)
target_link_libraries(bench_bgl PRIVATE tlmp::planning tlmp::automata_bgl benchmark::benchmark tlmp::options)

# Translator sizes and times per benchmark family, tlmp and `spin -f` side by side, with the
# LTL2BA and Spot reference sizes (a driver printing Markdown tables).
add_executable(bench_translate translate_table.cpp)
target_link_libraries(bench_translate PRIVATE tlmp::automata tlmp::options)
target_compile_definitions(bench_translate PRIVATE
  TLMP_BENCHMARKS_DIR="${PROJECT_SOURCE_DIR}/experiments/benchmarks")

# Closed-loop crossings per second and replanning latency (policy vs fresh search).
add_executable(bench_hybrid bench_hybrid.cpp)
target_include_directories(bench_hybrid PRIVATE ${PROJECT_SOURCE_DIR}/experiments)  # support/
target_link_libraries(bench_hybrid PRIVATE tlmp::hybrid tlmp::planning tlmp::options)
target_compile_definitions(bench_hybrid PRIVATE TLMP_WORLDS_DIR="${PROJECT_SOURCE_DIR}/experiments/worlds")

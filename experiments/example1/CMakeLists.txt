# example1: the paper's Example 1 end to end (Sec. VII, Fig. 1) — translation, triangulation,
# product, plan, the closed loop with event-driven and sampled supervision and with teleports —
# printed as a Markdown table beside the paper's figures, with a Fig.-1-like SVG (docs/hybrid.md).
# Every run is also checked by the continuous semantics (tlmp::verify).
add_executable(example1 main.cpp)
target_include_directories(example1 PRIVATE ${PROJECT_SOURCE_DIR}/experiments)  # support/
target_link_libraries(example1 PRIVATE tlmp::verify tlmp::hybrid tlmp::planning tlmp::abstraction
                      tlmp::automata tlmp::logic tlmp::options)
target_compile_definitions(example1 PRIVATE
  TLMP_EXAMPLE1_WORLD="${PROJECT_SOURCE_DIR}/experiments/worlds/example1.json")

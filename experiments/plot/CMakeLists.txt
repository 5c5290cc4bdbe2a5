# plot: the SVG line-chart writer of the experiments' figures (library tlmp::plot, tested in
# tests/plot) and its command-line front end `plot`, which draws a chart from a CSV file.
add_library(tlmp_plot svg_plot.cpp)
add_library(tlmp::plot ALIAS tlmp_plot)
target_include_directories(tlmp_plot PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tlmp_plot PRIVATE tlmp::options)
target_compile_features(tlmp_plot PUBLIC cxx_std_20)
add_executable(plot main.cpp)
target_link_libraries(plot PRIVATE tlmp::plot tlmp::options)

# A program built against an installed tlmp (README.md here): find_package and one target.
cmake_minimum_required(VERSION 3.25)
project(tlmp_consumer LANGUAGES CXX)

find_package(tlmp 0.1 REQUIRED)

add_executable(plan_example main.cpp)
# tlmp::planning brings its dependencies (abstraction, automata, logic, core) with it.
target_link_libraries(plan_example PRIVATE tlmp::planning)

# Peers of tlmp run side by side with it. ompl_ltl: OMPL's LTLPlanner
# (Debian libompl-dev 1.5) on tlmp's own triangulation, next to tlmp's certified plan and
# closed-loop trajectory (docs/peers-ompl.md). Built only when OMPL is installed; without it
# this folder builds nothing.
find_package(ompl QUIET)
if(NOT OMPL_FOUND)
  message(STATUS "OMPL not found: experiments/peers/ompl_ltl is not built "
                 "(Debian: apt-get install libompl-dev)")
  return()
endif()
message(STATUS "OMPL ${OMPL_VERSION}: building experiments/peers/ompl_ltl")

# omplConfig.cmake lists Boost shared libraries (filesystem, serialization, system) that
# Debian's libompl-dev does not pull in (only their runtime packages, which libompl.so itself
# records as needed): link those of the list that exist.
set(tlmp_ompl_libraries "")
foreach(lib IN LISTS OMPL_LIBRARIES)
  if(NOT IS_ABSOLUTE "${lib}" OR EXISTS "${lib}")
    list(APPEND tlmp_ompl_libraries "${lib}")
  endif()
endforeach()

# OMPL_INCLUDE_DIRS also lists /usr/include, which as -isystem would reorder the compiler's
# own search path (libstdc++'s #include_next): keep only the non-implicit directories.
set(tlmp_ompl_includes ${OMPL_INCLUDE_DIRS})
list(REMOVE_ITEM tlmp_ompl_includes ${CMAKE_CXX_IMPLICIT_INCLUDE_DIRECTORIES} /usr/include)

add_executable(ompl_ltl ompl_ltl.cpp)
target_include_directories(ompl_ltl PRIVATE ${PROJECT_SOURCE_DIR}/experiments)  # support/
# OMPL's config exports variables, not targets; its headers are SYSTEM so that the project's
# -Wall -Wextra -Wpedantic -Werror judge only our code.
target_include_directories(ompl_ltl SYSTEM PRIVATE ${tlmp_ompl_includes})
target_link_libraries(ompl_ltl PRIVATE ${tlmp_ompl_libraries} tlmp::hybrid tlmp::planning
                      tlmp::abstraction tlmp::automata tlmp::logic tlmp::options)
target_compile_features(ompl_ltl PRIVATE cxx_std_20)
target_compile_definitions(ompl_ltl PRIVATE
  TLMP_WORLDS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../worlds")

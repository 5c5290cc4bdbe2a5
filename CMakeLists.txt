cmake_minimum_required(VERSION 3.25)
project(tlmp VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Temporal-logic motion planning workbench (Fainekos, Kress-Gazit, Pappas 2005)")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

include(GNUInstallDirs)
set(CGAL_DO_NOT_WARN_ABOUT_CMAKE_BUILD_TYPE TRUE)  # Debug is for tests; benchmarks use Release
option(TLMP_WERROR "Treat warnings as errors (the test build turns this on)" OFF)
option(TLMP_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(TLMP_BUILD_TESTS "Build the Catch2 test executables" ON)
option(TLMP_BUILD_BENCHMARKS "Build the Google Benchmark drivers in experiments/bench" ON)
option(TLMP_BUILD_FUZZERS "Build the libFuzzer targets (needs clang)" OFF)
option(TLMP_BUILD_PYTHON "Build the Python package tlmp when pybind11 and Python are found" ON)

# The Python package (python/, docs/python.md), when pybind11 and Python's headers are found.
# Not under the sanitizers: a sanitized module needs libasan preloaded into the interpreter.
set(tlmp_python OFF)
if(TLMP_BUILD_PYTHON AND NOT TLMP_BUILD_FUZZERS AND NOT TLMP_SANITIZE)
  find_package(Python3 COMPONENTS Interpreter Development.Module)
  if(Python3_FOUND)
    find_package(pybind11 2.6 CONFIG)
  endif()
  if(Python3_FOUND AND pybind11_FOUND)
    set(tlmp_python ON)
  else()
    message(STATUS "tlmp: Python 3 development files or pybind11 not found: the Python package "
                   "is not built (scripts/install-deps installs them)")
  endif()
endif()

# Every target of the project gets the same warning and sanitizer flags through this interface.
# The targets link it as $<BUILD_INTERFACE:tlmp::options>: the flags (-Werror among them) are
# the project's own and must not reach a program built against an installed tlmp.
add_library(tlmp_options INTERFACE)
add_library(tlmp::options ALIAS tlmp_options)
target_compile_options(tlmp_options INTERFACE -Wall -Wextra -Wpedantic
                       $<$<BOOL:${TLMP_WERROR}>:-Werror>)
if(TLMP_SANITIZE)
  # -fno-sanitize=vptr: CGAL's arrangement code (Boolean set operations) downcasts faces in a
  # way UBSan's dynamic-type check reports, although the objects are of the right type.
  target_compile_options(tlmp_options INTERFACE -fsanitize=address,undefined -fno-sanitize=vptr
                         -fno-sanitize-recover=all -fno-omit-frame-pointer)
  target_link_options(tlmp_options INTERFACE -fsanitize=address,undefined)
endif()

# The module DAG (docs/design.md): core <- logic <- {automata, abstraction} <- planning <- hybrid
# <- verify <- cli (planning holds the product search of Sec. V between the two siblings and
# hybrid); automata <- crosscheck (external translators) <- cli.
add_subdirectory(core)
add_subdirectory(logic)
add_subdirectory(automata)
add_subdirectory(crosscheck)
add_subdirectory(abstraction)
add_subdirectory(planning)
add_subdirectory(hybrid)
add_subdirectory(verify)
add_subdirectory(cli)
if(tlmp_python)
  add_subdirectory(python)
endif()
include(cmake/install.cmake)

if(TLMP_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(TLMP_BUILD_BENCHMARKS)
  add_subdirectory(experiments/bench)
endif()
add_subdirectory(experiments/make_world)
add_subdirectory(experiments/example1)
add_subdirectory(experiments/campaign)
add_subdirectory(experiments/plot)
if(TLMP_BUILD_BENCHMARKS)
  add_subdirectory(experiments/peers)  # builds nothing unless OMPL is installed
endif()
if(TLMP_BUILD_FUZZERS)
  # clang before 16 rejects libstdc++ 12's std::ranges::subrange (llvm/llvm-project#44178),
  # which tlmp::logic uses; Debian 12 ships clang-16.
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang" OR CMAKE_CXX_COMPILER_VERSION VERSION_LESS 16)
    message(FATAL_ERROR "TLMP_BUILD_FUZZERS needs clang 16 or later "
                        "(configure with -DCMAKE_CXX_COMPILER=clang++-16)")
  endif()
  # Coverage instrumentation and sanitizers for every target; only the fuzzers themselves link
  # libFuzzer's driver (-fsanitize=fuzzer, tests/fuzz/CMakeLists.txt). See docs/fuzzing.md.
  target_compile_options(tlmp_options INTERFACE -fsanitize=fuzzer-no-link,address,undefined
                         -fno-sanitize-recover=all -fno-omit-frame-pointer -g)
  target_link_options(tlmp_options INTERFACE -fsanitize=address,undefined)
  add_subdirectory(tests/fuzz)
endif()

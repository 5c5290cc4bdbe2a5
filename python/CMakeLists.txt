# The Python package tlmp (docs/python.md): the extension module tlmp._tlmp (pybind11) over the
# public headers of logic, automata, abstraction, planning, hybrid and verify, wrapped by the
# pure-Python package python/tlmp (re-exports, docstrings, type stubs). Laid out in the build
# tree as python/tlmp/{__init__.py, __init__.pyi, _tlmp*.so}, so that PYTHONPATH=<build>/python
# imports it. One source file per module bound, so that they compile in parallel and rebuild
# independently (pybind11 translation units are slow to compile).
# An extension module is a shared object, so the static libraries it links are compiled as
# position-independent code (only they: the executables and tests keep Debian's default PIE).
set_target_properties(tlmp_logic tlmp_automata tlmp_abstraction tlmp_planning tlmp_hybrid
                      tlmp_verify tlmp_crosscheck PROPERTIES POSITION_INDEPENDENT_CODE ON)

pybind11_add_module(_tlmp MODULE NO_EXTRAS
  src/module.cpp src/logic.cpp src/automata.cpp src/abstraction.cpp src/planning.cpp
  src/hybrid.cpp src/verify.cpp)
target_link_libraries(_tlmp PRIVATE tlmp::planning tlmp::hybrid tlmp::verify tlmp::abstraction
                      tlmp::crosscheck tlmp::automata tlmp::logic tlmp::options)
set_target_properties(_tlmp PROPERTIES
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/tlmp)

set(tlmp_python_files __init__.py __init__.pyi py.typed)
foreach(file IN LISTS tlmp_python_files)
  configure_file(tlmp/${file} ${CMAKE_CURRENT_BINARY_DIR}/tlmp/${file} COPYONLY)
endforeach()

# Installed into the interpreter's own layout relative to the prefix: Debian's
# lib/python3/dist-packages when the interpreter is Debian's (its Python3_SITEARCH ends so),
# else lib/pythonX.Y/site-packages; PYTHONPATH=<prefix>/<dir> imports it.
if(Python3_SITEARCH MATCHES "/python3/dist-packages$")
  set(tlmp_python_default_dir lib/python3/dist-packages)
else()
  set(tlmp_python_default_dir lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/site-packages)
endif()
set(TLMP_PYTHON_INSTALL_DIR ${tlmp_python_default_dir} CACHE STRING
    "Where cmake --install puts the package tlmp, relative to the prefix")
install(TARGETS _tlmp LIBRARY DESTINATION ${TLMP_PYTHON_INSTALL_DIR}/tlmp)
list(TRANSFORM tlmp_python_files PREPEND tlmp/)
install(FILES ${tlmp_python_files} DESTINATION ${TLMP_PYTHON_INSTALL_DIR}/tlmp)

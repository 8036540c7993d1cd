# SPDX-License-Identifier: MIT
# The Python module `fuzzyq` (docs/PYTHON.md): pybind11 bindings over the library (the extension
# fuzzyq._fuzzyq) and a thin pure-Python layer (python/fuzzyq/). The build tree's python/
# directory is importable as it is: PYTHONPATH=build/python python3 -c "import fuzzyq".
pybind11_add_module(fuzzyq_python MODULE NO_EXTRAS
  src/callback_errors.cpp
  src/figures.cpp
  src/files.cpp
  src/module.cpp
  src/problems.cpp
  src/python_model.cpp
  src/results.cpp
  src/solve.cpp
  src/integrators.cpp
  src/tables.cpp)
set_target_properties(fuzzyq_python PROPERTIES
  OUTPUT_NAME _fuzzyq
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/fuzzyq)
target_link_libraries(fuzzyq_python PRIVATE fuzzyq spdlog::spdlog fuzzyq_flags)
# The pure-Python files beside the extension, so that the build tree is a package.
set(fuzzyq_python_files fuzzyq/__init__.py fuzzyq/_signatures.py fuzzyq/env.py fuzzyq/model.py
                        fuzzyq/plot.py)
foreach(file ${fuzzyq_python_files})
  configure_file(${file} ${CMAKE_CURRENT_BINARY_DIR}/${file} COPYONLY)
endforeach()
# Into the interpreter's site-packages under the install prefix (Debian's python3 reads
# PREFIX/lib/python3.X/dist-packages for /usr/local; another prefix goes on PYTHONPATH).
set(FUZZYQ_PYTHON_INSTALL_DIR
    "${CMAKE_INSTALL_LIBDIR}/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages"
    CACHE STRING "Where cmake --install puts the fuzzyq Python package, under the prefix")
install(TARGETS fuzzyq_python LIBRARY DESTINATION ${FUZZYQ_PYTHON_INSTALL_DIR}/fuzzyq)
install(FILES ${fuzzyq_python_files} DESTINATION ${FUZZYQ_PYTHON_INSTALL_DIR}/fuzzyq)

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
# The package carries its own copy of the drawing script, so that fuzzyq.plot needs no source tree
# and no installed share/fuzzyq; and py.typed, for type checkers (the stubs are generated below).
configure_file(${PROJECT_SOURCE_DIR}/tools/plot.py ${CMAKE_CURRENT_BINARY_DIR}/fuzzyq/_draw.py
               COPYONLY)
configure_file(fuzzyq/py.typed ${CMAKE_CURRENT_BINARY_DIR}/fuzzyq/py.typed COPYONLY)
# The type stubs, from the built package itself (python/make_stubs.py): again whenever the
# extension, the package's Python files or the generator change.
set(fuzzyq_python_sources)
foreach(file ${fuzzyq_python_files})
  list(APPEND fuzzyq_python_sources ${CMAKE_CURRENT_SOURCE_DIR}/${file})
endforeach()
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/fuzzyq/__init__.pyi
  COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/make_stubs.py ${CMAKE_CURRENT_BINARY_DIR}
  DEPENDS fuzzyq_python ${CMAKE_CURRENT_SOURCE_DIR}/make_stubs.py ${fuzzyq_python_sources}
  COMMENT "Writing the fuzzyq type stubs (fuzzyq/__init__.pyi)"
  VERBATIM)
add_custom_target(fuzzyq_python_stubs ALL DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/fuzzyq/__init__.pyi)
# Into the interpreter's site-packages under the install prefix (Debian's python3 reads
# PREFIX/lib/python3.X/dist-packages for /usr/local; another prefix goes on PYTHONPATH).
set(FUZZYQ_PYTHON_INSTALL_DIR
    "${CMAKE_INSTALL_LIBDIR}/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages"
    CACHE STRING "Where cmake --install puts the fuzzyq Python package, under the prefix")
install(TARGETS fuzzyq_python LIBRARY DESTINATION ${FUZZYQ_PYTHON_INSTALL_DIR}/fuzzyq)
install(FILES ${fuzzyq_python_files} ${CMAKE_CURRENT_BINARY_DIR}/fuzzyq/_draw.py
              ${CMAKE_CURRENT_BINARY_DIR}/fuzzyq/py.typed
              ${CMAKE_CURRENT_BINARY_DIR}/fuzzyq/__init__.pyi
        DESTINATION ${FUZZYQ_PYTHON_INSTALL_DIR}/fuzzyq)

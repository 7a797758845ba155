# The axo Python module: pybind11 over libident and libmodels, numpy arrays in and out.
# Built into build/python/axo (importable with PYTHONPATH=build/python); `cmake --install` puts it
# into the install prefix's site-packages (lib/python3/dist-packages under /usr, Debian's layout).
# Debian's interpreter, which has numpy, pytest and matplotlib from its packages (a pyenv or venv
# python3 earlier on PATH would not); -DPython3_EXECUTABLE=... chooses another.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 3.9 COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.10 CONFIG)
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(STATUS "pybind11 or Python 3 headers not found: no Python module (scripts/setup.sh installs them)")
  return()
endif()
set(AXO_PYTHON_DIR ${CMAKE_BINARY_DIR}/python)
# The interpreter and folder the pytest tests (tests/python) use.
set(AXO_PYTHON_EXECUTABLE ${Python3_EXECUTABLE} CACHE INTERNAL "")
set(AXO_PYTHON_DIR ${AXO_PYTHON_DIR} CACHE INTERNAL "")
pybind11_add_module(_axo MODULE
  src/module.cpp
  src/readers.cpp
  src/fits.cpp
  src/models.cpp
)
target_link_libraries(_axo PRIVATE axo::ident axo_version)
set_target_properties(_axo PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${AXO_PYTHON_DIR}/axo)

# The pure-Python half (typed records, docstrings, stubs) beside the compiled module.
set(AXO_PYTHON_FILES __init__.py readers.py _axo.pyi py.typed)
foreach(f ${AXO_PYTHON_FILES})
  configure_file(axo/${f} ${AXO_PYTHON_DIR}/axo/${f} COPYONLY)
endforeach()
# `cmake --install`: into the prefix's Python path (Debian: lib/python3/dist-packages), or where
# -DAXO_PYTHON_INSTALL_DIR says.
set(AXO_PYTHON_INSTALL_DIR lib/python3/dist-packages CACHE STRING
    "Where cmake --install puts the axo Python package, relative to the prefix")
install(TARGETS _axo LIBRARY DESTINATION ${AXO_PYTHON_INSTALL_DIR}/axo)
list(TRANSFORM AXO_PYTHON_FILES PREPEND axo/)
install(FILES ${AXO_PYTHON_FILES} DESTINATION ${AXO_PYTHON_INSTALL_DIR}/axo)

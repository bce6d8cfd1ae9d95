# The Python module: build/python/vibrosweep/ (the package and its extension _vibrosweep), importable with
# PYTHONPATH=build/python, installed by `cmake --install` into the prefix's site-packages; pytest tests under CTest.
find_package(pybind11 2.10 CONFIG REQUIRED)
set(VS_PY_DIR ${CMAKE_BINARY_DIR}/python/vibrosweep)
pybind11_add_module(_vibrosweep NO_EXTRAS python/module.cpp src/cli/provenance.cpp) # NO_EXTRAS: no LTO, no strip
target_link_libraries(_vibrosweep PRIVATE vibrosweep_core)
set_target_properties(_vibrosweep PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${VS_PY_DIR})
file(GLOB VS_PY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/vibrosweep/*.py)
foreach(f ${VS_PY_SOURCES})
  get_filename_component(name ${f} NAME)
  configure_file(${f} ${VS_PY_DIR}/${name} COPYONLY)
endforeach()
# site-packages relative to the prefix (lib/python3.11/site-packages), from the interpreter pybind11 found.
if(NOT VIBROSWEEP_PYTHON_INSTALL_DIR)
  execute_process(
    COMMAND ${PYTHON_EXECUTABLE} -c
            "import sysconfig; print(sysconfig.get_path('purelib', 'posix_prefix', {'base': ''}).lstrip('/'))"
    OUTPUT_VARIABLE VIBROSWEEP_PYTHON_INSTALL_DIR OUTPUT_STRIP_TRAILING_WHITESPACE)
endif()
install(TARGETS _vibrosweep LIBRARY DESTINATION ${VIBROSWEEP_PYTHON_INSTALL_DIR}/vibrosweep)
install(FILES ${VS_PY_SOURCES} DESTINATION ${VIBROSWEEP_PYTHON_INSTALL_DIR}/vibrosweep)

execute_process(COMMAND /usr/bin/python3 -c "import pytest, h5py, numpy" RESULT_VARIABLE VS_NO_PYTEST OUTPUT_QUIET
                ERROR_QUIET)
if(VS_NO_PYTEST EQUAL 0)
  # The module against the real program's files, bit for bit (tests/python/test_module.py), the Fig. 7(a) example and
  # `cmake --install` of this build tree into a temporary prefix.
  add_test(NAME python_module
           COMMAND ${CMAKE_COMMAND} -E env VIBROSWEEP_CLI=$<TARGET_FILE:vibrosweep> PYTHONPATH=${CMAKE_BINARY_DIR}/python
                   VIBROSWEEP_BUILD=${CMAKE_BINARY_DIR} VIBROSWEEP_CMAKE=${CMAKE_COMMAND} MPLBACKEND=Agg
                   /usr/bin/python3 -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/tests/python/test_module.py)
  set_tests_properties(python_module PROPERTIES TIMEOUT 300)
else()
  message(STATUS "Python module test left out: /usr/bin/python3 cannot import pytest, h5py and numpy")
endif()

# The Python module `spacedyn` (docs/python.md): the pybind11 extension `_spacedyn` in the package
# directory ${PROJECT_BINARY_DIR}/python/spacedyn/ beside its __init__.py, so that
# PYTHONPATH=<build>/python imports it; installed into <prefix>/${SPACEDYN_INSTALL_PYTHONDIR}/spacedyn/.
# Skipped, with a STATUS message, under sanitizers or libFuzzer (an instrumented module cannot be
# loaded into an uninstrumented python3) and when pybind11, the Python headers or numpy are missing.
if(SPACEDYN_SANITIZE)
  message(STATUS "Python module: skipped (SPACEDYN_SANITIZE=${SPACEDYN_SANITIZE}: a sanitizer-instrumented module cannot be loaded into an uninstrumented python3)")
  return()
endif()
if(SPACEDYN_BUILD_FUZZ)
  message(STATUS "Python module: skipped (SPACEDYN_BUILD_FUZZ: the libFuzzer-instrumented library cannot be loaded into python3)")
  return()
endif()

# The Debian interpreter, deterministically: Debian's python3-numpy, python3-pytest and
# pybind11-dev are for /usr/bin/python3, not for another python3 earlier on PATH (pyenv, a
# virtualenv). -DPython3_EXECUTABLE=... chooses another one.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python interpreter of the spacedyn module")
endif()
find_package(Python3 3.8 COMPONENTS Interpreter Development.Module)
if(NOT Python3_FOUND)
  message(STATUS "Python module: skipped (no Python 3 interpreter with its headers: apt-get install python3-dev)")
  return()
endif()
execute_process(COMMAND ${Python3_EXECUTABLE} -c "import numpy"
                RESULT_VARIABLE SPACEDYN_NUMPY_MISSING OUTPUT_QUIET ERROR_QUIET)
if(SPACEDYN_NUMPY_MISSING)
  message(STATUS "Python module: skipped (${Python3_EXECUTABLE} cannot import numpy: apt-get install python3-numpy)")
  return()
endif()
find_package(pybind11 2.6 CONFIG QUIET)
if(NOT pybind11_FOUND)
  message(STATUS "Python module: skipped (pybind11 not found: apt-get install pybind11-dev)")
  return()
endif()
message(STATUS "Python module: building for ${Python3_EXECUTABLE} (Python ${Python3_VERSION}, pybind11 ${pybind11_VERSION})")

# A module is a shared object: the static library it links must be position independent.
# -fno-semantic-interposition keeps the optimisations -fPIC would forbid (inlining and direct
# calls of the library's own global functions), so the library's speed is that of -fPIE.
# spacedyn_cli (the tool's commands, for teleoperation scenarios and `reproduce`) too.
set_target_properties(spacedyn spacedyn_cli PROPERTIES POSITION_INDEPENDENT_CODE ON)
if(NOT BUILD_SHARED_LIBS AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(spacedyn PRIVATE -fno-semantic-interposition)
endif()

set(SPACEDYN_PYTHON_PACKAGE_DIR ${PROJECT_BINARY_DIR}/python/spacedyn)
# NO_EXTRAS: no LTO and no stripping (a shorter build; the bindings are not the hot path).
pybind11_add_module(_spacedyn MODULE NO_EXTRAS
  src/module.cpp
  src/convert.cpp
  src/model.cpp
  src/state.cpp
  src/algorithms.cpp
  src/compose.cpp
  src/teleop.cpp
  src/batch.cpp
)
target_link_libraries(_spacedyn PRIVATE spacedyn::spacedyn spacedyn_cli)
set_target_properties(_spacedyn PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${SPACEDYN_PYTHON_PACKAGE_DIR})
# The package's Python files and type stubs (_spacedyn/*.pyi, with py.typed: PEP 561), beside
# the module in the build tree as in the install tree.
set(SPACEDYN_PYTHON_FILES __init__.py py.typed _spacedyn/__init__.pyi _spacedyn/batch.pyi
    _spacedyn/reference.pyi)
foreach(file IN LISTS SPACEDYN_PYTHON_FILES)
  configure_file(spacedyn/${file} ${SPACEDYN_PYTHON_PACKAGE_DIR}/${file} COPYONLY)
endforeach()

if(SPACEDYN_INSTALL)
  # Debian's layout for modules of the system python3 (any Python 3 version).
  set(SPACEDYN_INSTALL_PYTHONDIR "lib/python3/dist-packages" CACHE STRING
      "Where cmake --install puts the spacedyn package, relative to the prefix")
  install(TARGETS _spacedyn LIBRARY DESTINATION ${SPACEDYN_INSTALL_PYTHONDIR}/spacedyn)
  if(BUILD_SHARED_LIBS)  # the installed module finds the installed libspacedyn.so
    include(GNUInstallDirs)
    file(RELATIVE_PATH SPACEDYN_PYTHON_TO_LIB /${SPACEDYN_INSTALL_PYTHONDIR}/spacedyn /${CMAKE_INSTALL_LIBDIR})
    set_target_properties(_spacedyn PROPERTIES INSTALL_RPATH "$ORIGIN/${SPACEDYN_PYTHON_TO_LIB}")
  endif()
  install(FILES spacedyn/__init__.py spacedyn/py.typed
          DESTINATION ${SPACEDYN_INSTALL_PYTHONDIR}/spacedyn)
  install(FILES spacedyn/_spacedyn/__init__.pyi spacedyn/_spacedyn/batch.pyi
                spacedyn/_spacedyn/reference.pyi
          DESTINATION ${SPACEDYN_INSTALL_PYTHONDIR}/spacedyn/_spacedyn)
endif()

if(SPACEDYN_BUILD_TESTS)
  set(SPACEDYN_PYTHON_TEST_ENVIRONMENT
      "PYTHONPATH=${PROJECT_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1;SPACEDYN_TEST_DATA_DIR=${PROJECT_SOURCE_DIR}/tests/data;SPACEDYN_SOURCE_DIR=${PROJECT_SOURCE_DIR};SPACEDYN_CLI_PATH=$<TARGET_FILE:spacedyn_app>")
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import pytest"
                  RESULT_VARIABLE SPACEDYN_PYTEST_MISSING OUTPUT_QUIET ERROR_QUIET)
  if(SPACEDYN_PYTEST_MISSING)
    message(STATUS "Python module: tests skipped (${Python3_EXECUTABLE} cannot import pytest: apt-get install python3-pytest)")
  else()
    # -p no:cacheprovider and PYTHONDONTWRITEBYTECODE: nothing is written into the source tree.
    add_test(NAME python_tests
             COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
    set_tests_properties(python_tests PROPERTIES ENVIRONMENT "${SPACEDYN_PYTHON_TEST_ENVIRONMENT}")
  endif()
  # The stubs against the built module: every bound name is in them, and nothing else.
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import mypy.stubtest"
                  RESULT_VARIABLE SPACEDYN_MYPY_MISSING OUTPUT_QUIET ERROR_QUIET)
  if(SPACEDYN_MYPY_MISSING)
    message(STATUS "Python module: stub check skipped (${Python3_EXECUTABLE} cannot import mypy.stubtest: apt-get install mypy)")
  else()
    # MYPYPATH: the stubs in the build tree; mypy's cache goes to build/python/.mypy_cache
    add_test(NAME python_stubtest
             COMMAND ${Python3_EXECUTABLE} -m mypy.stubtest --mypy-config-file /dev/null spacedyn)
    set_tests_properties(python_stubtest PROPERTIES ENVIRONMENT
      "${SPACEDYN_PYTHON_TEST_ENVIRONMENT};MYPYPATH=${PROJECT_BINARY_DIR}/python")
  endif()
endif()

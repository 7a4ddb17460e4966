cmake_minimum_required(VERSION 3.22)
project(spacedyn VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SPACEDYN_BUILD_TESTS "Build the GoogleTest suite" ON)
option(SPACEDYN_BUILD_BENCH "Build the Google Benchmark suite (bench/)" ON)
set(SPACEDYN_SANITIZE "" CACHE STRING "Sanitizers to enable, e.g. address,undefined")
option(BUILD_SHARED_LIBS "Build libspacedyn as a shared library (default: static)" OFF)
option(SPACEDYN_INSTALL "Generate the install rules (cmake --install)" ${PROJECT_IS_TOP_LEVEL})
option(SPACEDYN_EIGEN_NO_MALLOC_CHECK "Build with EIGEN_RUNTIME_NO_MALLOC (test_no_alloc then forbids Eigen heap use; Debug)" OFF)
option(SPACEDYN_BUILD_FUZZ "Build the libFuzzer targets in fuzz/ (needs clang++)" OFF)
option(SPACEDYN_BUILD_PYTHON "Build the Python module (python/; needs pybind11-dev, python3-dev, python3-numpy)" ON)
option(SPACEDYN_PORTABLE "Build the plain C++ fallbacks of libspacedyn/src/compiler.hpp (no vector extension, builtins or attributes)" OFF)

# Warnings are errors in every target of this project.
add_compile_options(-Wall -Wextra -Wpedantic -Werror)
if(SPACEDYN_SANITIZE)
  add_compile_options(-fsanitize=${SPACEDYN_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${SPACEDYN_SANITIZE})
endif()
if(SPACEDYN_PORTABLE)
  add_compile_definitions(SPACEDYN_PORTABLE)  # every target: the tests include private headers
endif()
# SPACEDYN_BUILD_FUZZ puts libFuzzer's coverage (-fsanitize=fuzzer-no-link, clang) into the code
# that reads and checks the fuzzed input only (libspacedyn/ and apps/CMakeLists.txt): the numeric
# core runs at plain sanitizer speed, so one build serves the fuzz targets and the test suite.

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)

add_subdirectory(libspacedyn)
add_subdirectory(apps)
if(SPACEDYN_INSTALL)
  include(cmake/SpacedynInstall.cmake)
endif()

if(SPACEDYN_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()

if(SPACEDYN_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()

if(SPACEDYN_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()

if(SPACEDYN_BUILD_PYTHON)
  add_subdirectory(python)  # skips itself (a STATUS message says why) if it cannot be built
endif()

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
option(SPACEDYN_EIGEN_NO_MALLOC_CHECK "Build with EIGEN_RUNTIME_NO_MALLOC (test_no_alloc then forbids Eigen heap use; Debug)" OFF)
option(SPACEDYN_BUILD_FUZZ "Build the libFuzzer targets in fuzz/ (needs clang++)" OFF)

# Warnings are errors in every target of this project.
add_compile_options(-Wall -Wextra -Wpedantic -Werror)
if(SPACEDYN_SANITIZE)
  add_compile_options(-fsanitize=${SPACEDYN_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${SPACEDYN_SANITIZE})
endif()
if(SPACEDYN_BUILD_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link)  # libFuzzer coverage in every target (clang)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)

add_subdirectory(libspacedyn)
add_subdirectory(apps)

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

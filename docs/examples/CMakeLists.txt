# A project that uses an installed spacedyn. Build it against an install prefix:
#   cmake --install build --prefix /tmp/spacedyn-install
#   cmake -S docs/examples -B build-example -DCMAKE_PREFIX_PATH=/tmp/spacedyn-install
#   cmake --build build-example && ./build-example/consumer
cmake_minimum_required(VERSION 3.22)
project(spacedyn_consumer LANGUAGES CXX)

find_package(spacedyn 0.1 REQUIRED)

add_executable(consumer consumer.cpp)
target_compile_features(consumer PRIVATE cxx_std_17)
# The imported target brings the include directory and Eigen.
target_link_libraries(consumer PRIVATE spacedyn::spacedyn)
# Where the package installed its model files (set by spacedynConfig.cmake).
target_compile_definitions(consumer PRIVATE SPACEDYN_MODELS_DIR="${spacedyn_MODELS_DIR}")

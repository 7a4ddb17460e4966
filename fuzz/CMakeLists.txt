# libFuzzer targets (clang only). Configure a separate build directory:
#   cmake -S . -B build-fuzz -G Ninja -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_BUILD_TYPE=Debug \
#     -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g" -DSPACEDYN_SANITIZE=address,undefined -DSPACEDYN_BUILD_FUZZ=ON \
#     -DSPACEDYN_BUILD_TESTS=OFF -DSPACEDYN_BUILD_BENCH=OFF
# Run: build-fuzz/fuzz/fuzz_model_json -max_total_time=60 fuzz/corpus/model_json
# (see docs/reliability.md). The top-level CMakeLists adds -fsanitize=fuzzer-no-link
# to every target, so the library is coverage-instrumented too.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "SPACEDYN_BUILD_FUZZ needs clang++ (libFuzzer): -DCMAKE_CXX_COMPILER=clang++-14")
endif()

function(spacedyn_fuzzer name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARGN})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endfunction()

spacedyn_fuzzer(fuzz_model_json spacedyn::spacedyn)
spacedyn_fuzzer(fuzz_eval_input spacedyn_cli)
spacedyn_fuzzer(fuzz_teleop_scenario spacedyn_cli)
spacedyn_fuzzer(fuzz_rt_line spacedyn_cli)
if(EXISTS ${PROJECT_SOURCE_DIR}/libspacedyn/include/spacedyn/io/urdf.hpp)
  spacedyn_fuzzer(fuzz_urdf spacedyn::spacedyn)
endif()

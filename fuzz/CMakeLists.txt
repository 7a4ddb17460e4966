# libFuzzer targets (clang only), built beside the test suite in the sanitizer build:
#   cmake -S . -B build-asan -G Ninja -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_BUILD_TYPE=Debug \
#     -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g1" -DSPACEDYN_SANITIZE=address,undefined -DSPACEDYN_BUILD_FUZZ=ON \
#     -DSPACEDYN_BUILD_BENCH=OFF
# Run: bash fuzz/run.sh build-asan 60 (see docs/reliability.md). The library's input layers and
# the command parsers are coverage-instrumented too (-fsanitize=fuzzer-no-link, the top-level
# CMakeLists.txt); the numeric core is not.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "SPACEDYN_BUILD_FUZZ needs clang++ (libFuzzer): -DCMAKE_CXX_COMPILER=clang++-14")
endif()

function(spacedyn_fuzzer name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARGN})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer-no-link)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endfunction()

spacedyn_fuzzer(fuzz_model_json spacedyn::spacedyn)
spacedyn_fuzzer(fuzz_eval_input spacedyn_cli)
spacedyn_fuzzer(fuzz_teleop_scenario spacedyn_cli)
spacedyn_fuzzer(fuzz_rt_line spacedyn_cli)
spacedyn_fuzzer(fuzz_serve_message spacedyn_cli)
if(EXISTS ${PROJECT_SOURCE_DIR}/libspacedyn/include/spacedyn/io/urdf.hpp)
  spacedyn_fuzzer(fuzz_urdf spacedyn::spacedyn)
endif()

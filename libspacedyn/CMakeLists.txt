add_library(spacedyn
  src/model.cpp
  src/inertia_rules.cpp
  src/rotation.cpp
  src/state.cpp
  src/data.cpp
  src/mimic.cpp
  src/checks.cpp
  src/kinematics.cpp
  src/jacobians.cpp
  src/frames.cpp
  src/inertia_matrix.cpp
  src/inverse_dynamics.cpp
  src/forward_dynamics.cpp
  src/generalized_jacobian.cpp
  src/momentum.cpp
  src/centroid_jacobian.cpp
  src/integrator.cpp
  src/compose.cpp
  src/reaction.cpp
  src/reference/kinematics.cpp
  src/reference/rnea.cpp
  src/reference/crba.cpp
  src/reference/aba.cpp
  src/reference/generalized_jacobian.cpp
  src/controllers/controller.cpp
  src/teleop/simulation.cpp
  src/models/rrc7.cpp
  src/io/files.cpp
  src/io/model_json.cpp
  src/io/urdf_import.cpp
  src/io/urdf_export.cpp
  src/io/assembly.cpp
  src/tree_ldlt.cpp
)
add_library(spacedyn::spacedyn ALIAS spacedyn)
if(SPACEDYN_BUILD_FUZZ)
  # libFuzzer's coverage where input is parsed and checked (the top-level CMakeLists.txt)
  set_source_files_properties(src/model.cpp src/inertia_rules.cpp src/mimic.cpp src/checks.cpp
    src/compose.cpp src/io/files.cpp src/io/model_json.cpp src/io/urdf_import.cpp
    src/io/urdf_export.cpp src/io/assembly.cpp PROPERTIES COMPILE_OPTIONS -fsanitize=fuzzer-no-link)
endif()
target_include_directories(spacedyn PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
# spacedyn_internal: the library's private I/O headers (src/io/: files.hpp, json_reader.hpp) for
# the tool, the tests and the fuzzers of this build tree; never installed.
add_library(spacedyn_internal INTERFACE)
target_include_directories(spacedyn_internal INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(spacedyn_internal INTERFACE spacedyn nlohmann_json::nlohmann_json)
# spacedyn/version.hpp (SPACEDYN_VERSION_STRING, ...) is generated from the project version.
set(SPACEDYN_VERSION_HEADER ${CMAKE_CURRENT_BINARY_DIR}/include/spacedyn/version.hpp CACHE INTERNAL "")
configure_file(${PROJECT_SOURCE_DIR}/cmake/version.hpp.in ${SPACEDYN_VERSION_HEADER} @ONLY)
target_include_directories(spacedyn PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:include>)
# URDF I/O (src/io/urdf*.cpp only): urdfdom parses, TinyXML2 gives line numbers and writes.
find_package(urdfdom REQUIRED)
find_package(tinyxml2 REQUIRED)
target_link_libraries(spacedyn PUBLIC Eigen3::Eigen PRIVATE nlohmann_json::nlohmann_json
                      urdfdom::urdfdom_model tinyxml2::tinyxml2)
# Eigen picks its aligned allocator by compile flags: plain malloc where glibc's is 16-byte
# aligned, its own offset-storing allocator under -fsanitize=address or with 32-byte (AVX)
# alignment. Objects such as Data are allocated in the library and freed in the caller, so both
# must agree: the library and every consumer use Eigen's own allocator (it only runs when a
# workspace is sized, never on the hot path).
target_compile_definitions(spacedyn PUBLIC EIGEN_MALLOC_ALREADY_ALIGNED=0)
if(SPACEDYN_EIGEN_NO_MALLOC_CHECK)
  # PUBLIC: the library and every consumer must agree on Eigen's malloc check
  target_compile_definitions(spacedyn PUBLIC EIGEN_RUNTIME_NO_MALLOC)
endif()

add_library(spacedyn
  src/model.cpp
  src/rotation.cpp
  src/state.cpp
  src/data.cpp
  src/kinematics.cpp
  src/jacobians.cpp
  src/inertia_matrix.cpp
  src/inverse_dynamics.cpp
  src/forward_dynamics.cpp
  src/generalized_jacobian.cpp
  src/momentum.cpp
  src/integrator.cpp
  src/reaction.cpp
  src/controllers/controller.cpp
  src/teleop/simulation.cpp
  src/models/rrc7.cpp
  src/io/model_json.cpp
)
add_library(spacedyn::spacedyn ALIAS spacedyn)
target_include_directories(spacedyn PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(spacedyn PUBLIC Eigen3::Eigen PRIVATE nlohmann_json::nlohmann_json)
if(SPACEDYN_EIGEN_NO_MALLOC_CHECK)
  # PUBLIC: the library and every consumer must agree on Eigen's malloc check
  target_compile_definitions(spacedyn PUBLIC EIGEN_RUNTIME_NO_MALLOC)
endif()

# One GoogleTest executable per tests/test_*.cpp (tests mirror source files).
include(GoogleTest)
file(GLOB SPACEDYN_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src ${SPACEDYN_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE spacedyn::spacedyn spacedyn_cli nlohmann_json::nlohmann_json
                        GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    SPACEDYN_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
    SPACEDYN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    SPACEDYN_CLI_PATH="$<TARGET_FILE:spacedyn_app>")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endforeach()

# test_urdf_oracles: Orocos KDL (kdl_parser) and MuJoCo read the same URDF files independently.
if(TARGET test_urdf_oracles)
  find_package(orocos_kdl REQUIRED)
  # the library itself: Debian's mujoco::mujoco target names a missing qhull include directory
  find_library(SPACEDYN_MUJOCO mujoco REQUIRED)
  find_library(SPACEDYN_KDL_PARSER kdl_parser REQUIRED)
  target_include_directories(test_urdf_oracles PRIVATE ${orocos_kdl_INCLUDE_DIRS})
  target_link_libraries(test_urdf_oracles PRIVATE ${SPACEDYN_KDL_PARSER} ${orocos_kdl_LIBRARIES} ${SPACEDYN_MUJOCO})
endif()

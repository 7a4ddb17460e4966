# spacedyn_cli: the command implementations (also linked by the tests);
# spacedyn: the command-line tool.
add_library(spacedyn_cli STATIC
  cli.cpp
  options.cpp
  process.cpp
  model_loader.cpp
  eval.cpp
  teleop_commands.cpp
  info.cpp
  convert.cpp
  compose.cpp
  rt.cpp
  rt_loop.cpp
)
target_include_directories(spacedyn_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
find_package(Threads REQUIRED)
target_link_libraries(spacedyn_cli PUBLIC spacedyn::spacedyn spacedyn_internal Threads::Threads)

add_executable(spacedyn_app main.cpp)
set_target_properties(spacedyn_app PROPERTIES OUTPUT_NAME spacedyn)
target_link_libraries(spacedyn_app PRIVATE spacedyn_cli)

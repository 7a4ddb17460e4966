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
  rt_serve.cpp
  view.cpp
)
target_include_directories(spacedyn_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
if(SPACEDYN_BUILD_FUZZ)
  target_compile_options(spacedyn_cli PRIVATE -fsanitize=fuzzer-no-link)  # the command parsers
endif()

# The viewer's page embeds three.js from Debian's libjs-three and the files of viewer/, each
# turned into a generated .cpp in the build tree (nothing is downloaded).
set(SPACEDYN_THREE_JS_DIR "/usr/share/javascript/three" CACHE PATH
    "three.js r111 (three.min.js, examples/js/controls/OrbitControls.js), Debian's libjs-three")
set(spacedyn_embedded
    three_js "${SPACEDYN_THREE_JS_DIR}/three.min.js"
    orbit_controls_js "${SPACEDYN_THREE_JS_DIR}/examples/js/controls/OrbitControls.js"
    viewer_html "${CMAKE_CURRENT_SOURCE_DIR}/viewer/viewer.html"
    viewer_js "${CMAKE_CURRENT_SOURCE_DIR}/viewer/viewer.js"
    viewer_css "${CMAKE_CURRENT_SOURCE_DIR}/viewer/viewer.css")
foreach(file IN ITEMS three.min.js examples/js/controls/OrbitControls.js)
  if(NOT EXISTS "${SPACEDYN_THREE_JS_DIR}/${file}")
    message(FATAL_ERROR "spacedyn view needs ${SPACEDYN_THREE_JS_DIR}/${file}: apt-get install libjs-three (or set SPACEDYN_THREE_JS_DIR)")
  endif()
endforeach()
while(spacedyn_embedded)
  list(POP_FRONT spacedyn_embedded name input)
  set(output "${CMAKE_CURRENT_BINARY_DIR}/embedded_${name}.cpp")
  add_custom_command(OUTPUT "${output}"
    COMMAND ${CMAKE_COMMAND} -DINPUT=${input} -DOUTPUT=${output} -DNAME=${name}
            -P "${PROJECT_SOURCE_DIR}/cmake/EmbedFile.cmake"
    DEPENDS "${input}" "${PROJECT_SOURCE_DIR}/cmake/EmbedFile.cmake"
    COMMENT "Embedding ${input}" VERBATIM)
  target_sources(spacedyn_cli PRIVATE "${output}")
endwhile()
# The live view of `rt --serve`: Debian's header-only websocketpp on standalone Asio
# (libwebsocketpp-dev, libasio-dev), included through websocketpp.hpp as system headers.
find_path(SPACEDYN_WEBSOCKETPP_INCLUDE_DIR websocketpp/server.hpp)
find_path(SPACEDYN_ASIO_INCLUDE_DIR asio.hpp)
if(NOT SPACEDYN_WEBSOCKETPP_INCLUDE_DIR OR NOT SPACEDYN_ASIO_INCLUDE_DIR)
  message(FATAL_ERROR "spacedyn rt --serve needs websocketpp and standalone Asio: apt-get install libwebsocketpp-dev libasio-dev")
endif()
target_include_directories(spacedyn_cli SYSTEM PUBLIC ${SPACEDYN_WEBSOCKETPP_INCLUDE_DIR} ${SPACEDYN_ASIO_INCLUDE_DIR})
if(SPACEDYN_SANITIZE MATCHES "thread" AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # g++ warns that ThreadSanitizer does not model Asio's atomic_thread_fence (-Wtsan); the TSan
  # job checks the library's threads (test_threads), not the server's
  set_source_files_properties(rt_serve.cpp PROPERTIES COMPILE_OPTIONS -Wno-tsan)
endif()
find_package(Threads REQUIRED)
target_link_libraries(spacedyn_cli PUBLIC spacedyn::spacedyn spacedyn_internal Threads::Threads)

add_executable(spacedyn_app main.cpp)
set_target_properties(spacedyn_app PROPERTIES OUTPUT_NAME spacedyn)
target_link_libraries(spacedyn_app PRIVATE spacedyn_cli)

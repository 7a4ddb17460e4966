#pragma once
// Debian's websocketpp 0.8 on standalone Asio (header-only; libwebsocketpp-dev, libasio-dev),
// included in one place: the configuration macros, and the project's warnings off for these
// third-party headers only. The server of `spacedyn rt --serve` and the tests' client use it.
#ifndef ASIO_STANDALONE
#define ASIO_STANDALONE
#endif
#ifndef _WEBSOCKETPP_CPP11_STL_
#define _WEBSOCKETPP_CPP11_STL_
#endif

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpedantic"
#pragma GCC diagnostic ignored "-Wunused-parameter"
#pragma GCC diagnostic ignored "-Wdeprecated-declarations"
#include <asio/steady_timer.hpp>
#include <websocketpp/client.hpp>
#include <websocketpp/config/asio_no_tls.hpp>
#include <websocketpp/config/asio_no_tls_client.hpp>
#include <websocketpp/server.hpp>
#pragma GCC diagnostic pop

// SPDX-License-Identifier: MIT
/// @file
/// @brief Asio's compiled part, once for the whole program. director_io defines
///        BOOST_ASIO_SEPARATE_COMPILATION for itself and every target that links it, so the other
///        files see only Asio's declarations and templates: each Asio user compiles about 30 %
///        faster (docs/performance.md, "Build time").
#include <utility>  // before any Asio header: see io/asio.hpp

#include <boost/asio/impl/src.hpp>

// SPDX-License-Identifier: MIT
/// @file
/// @brief The viewer server: the page and the frame stream
///        (docs/viewer-stream.md) for whatever runs — `director live`, a
///        DataView player, a test — on the real-time runner.
///
/// What runs hands it frames, device status and strip events; it encodes
/// each message once and sends it to every page and script connected:
/// frames and status into latest slots (a slow reader gets the newest,
/// never a backlog), events and replies in order (bounded). Every new
/// connection gets the hello, DataView's track, the last kRecentEvents
/// events, and the latest status, DataView state and frame, so it starts
/// complete.
/// Requests from a page go to callbacks: typed utterances to the utterance
/// handler (the live system's speech source), player controls to the
/// control handler (DataView); each request with an id gets a reply with
/// the handler's Status. A request nobody handles is refused with the
/// reason, and the connection goes on.
#pragma once

#include <cstdint>
#include <deque>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "server/viewer/stream.hpp"
#include "server/viewer/web_server.hpp"

namespace director::viewer {

/// The default --view address.
inline constexpr std::uint16_t kDefaultViewPort = 8700;
/// Events replayed to a page that connects late.
inline constexpr std::size_t kRecentEvents = 200;

/// Latest-slot assignment (web_server.hpp): lower goes first.
inline constexpr std::size_t kStatusSlot = 0;
inline constexpr std::size_t kDataViewSlot = 1;
inline constexpr std::size_t kFrameSlot = 2;

struct ViewerConfig {
  WebServerConfig web;  ///< address, port, the page's files, bounds
  HelloInfo hello;      ///< mode, title, frame rate
};

/// An utterance typed in a page (or sent by a script).
struct TypedUtterance {
  std::string text;
  Instant receivedAt{};  ///< the runner's clock when the message arrived
  ConnectionId from = 0;
};

struct ViewerStats {
  std::uint64_t framesPublished = 0;
  std::uint64_t eventsPublished = 0;
  std::uint64_t utterances = 0;       ///< typed utterances handed to the handler
  std::uint64_t requestsRefused = 0;  ///< bad or unhandled requests
  WebServerStats web;
};

class ViewerServer {
 public:
  ViewerServer(io::RealtimeRunner& runner, ViewerConfig config);
  ViewerServer(const ViewerServer&) = delete;
  ViewerServer& operator=(const ViewerServer&) = delete;

  Status start();
  void stop();
  [[nodiscard]] std::string url() const { return web_.url(); }
  [[nodiscard]] std::uint16_t port() const { return web_.port(); }

  /// Typed utterances; the Status is the page's reply ("ok" or the reason).
  void setUtteranceHandler(std::function<Status(const TypedUtterance&)> handler) {
    utterance_ = std::move(handler);
  }
  /// DataView's player controls (play, pause, seek, speed, loop, model).
  void setControlHandler(std::function<Status(const Request&)> handler) {
    control_ = std::move(handler);
  }

  /// One frame to every connection (latest wins); returns its sequence.
  std::uint64_t publishFrame(const FrameInputs& frame);
  void publishStatus(Instant at, std::span<const DeviceStatusView> devices);
  void publishEvent(const StripEvent& event);
  void publishDataView(const DataViewState& state);
  /// DataView's whole-recording track (streams and kept segments).
  void publishTrack(const TrackView& track);

  [[nodiscard]] ViewerStats stats() const;
  WebServer& web() { return web_; }

 private:
  void onOpen(ConnectionId id);
  void onMessage(ConnectionId id, std::string_view text);

  io::RealtimeRunner& runner_;
  ViewerConfig config_;
  WebServer web_;
  std::function<Status(const TypedUtterance&)> utterance_;
  std::function<Status(const Request&)> control_;
  Message hello_;
  Message frame_;
  Message status_;
  Message dataView_;
  Message track_;
  std::deque<Message> recent_;
  std::uint64_t frameSeq_ = 0;
  std::uint64_t eventSeq_ = 0;
  ViewerStats stats_;
};

/// A --view HOST:PORT (port 0: any free port) into the config's address and
/// port; false with the reason in `error` otherwise.
[[nodiscard]] bool parseViewAddress(std::string_view text, WebServerConfig& config,
                                    std::string& error);

}  // namespace director::viewer

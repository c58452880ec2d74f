// SPDX-License-Identifier: MIT
/// @file
/// @brief The viewer server: frames, status, DataView state and events published to every page
///        (latest wins per slot, recent events replayed to a page that connects late), typed
///        utterances and player controls routed to their handlers (viewer_server.hpp).
#include "server/viewer/viewer_server.hpp"

#include "server/bms_client.hpp"

namespace director::viewer {

ViewerServer::ViewerServer(io::RealtimeRunner& runner, ViewerConfig config)
    : runner_(runner),
      config_(std::move(config)),
      web_(runner, config_.web),
      hello_(makeMessage(encodeHello(config_.hello))) {
  web_.setOpenHandler([this](ConnectionId id) { onOpen(id); });
  web_.setMessageHandler([this](ConnectionId id, std::string_view text) { onMessage(id, text); });
}

Status ViewerServer::start() {
  return web_.start();
}

void ViewerServer::stop() {
  web_.stop();
}

void ViewerServer::onOpen(ConnectionId id) {
  web_.send(id, hello_);
  if (track_) web_.send(id, track_);
  for (const Message& m : recent_) web_.send(id, m);
  if (status_) web_.sendLatest(id, kStatusSlot, status_);
  if (dataView_) web_.sendLatest(id, kDataViewSlot, dataView_);
  if (frame_) web_.sendLatest(id, kFrameSlot, frame_);
}

void ViewerServer::onMessage(ConnectionId id, std::string_view text) {
  const ParsedRequest parsed = parseRequest(text);
  Status status = parsed.status;
  if (parsed.request) {
    const Request& r = *parsed.request;
    if (r.type == Request::Type::Utterance) {
      if (!utterance_) {
        status = {Errc::Unsupported, "utterance: this viewer takes no speech (" +
                                         std::string(viewerModeName(config_.hello.mode)) + ")"};
      } else {
        ++stats_.utterances;
        status = utterance_(TypedUtterance{r.text, runner_.now(), id});
      }
    } else if (!control_) {
      status = {Errc::Unsupported, std::string(requestTypeName(r.type)) +
                                       ": this viewer has no player (it shows a live system)"};
    } else {
      status = control_(r);
    }
  }
  if (!status) ++stats_.requestsRefused;
  // Every request is answered: with its id when it had one, and always
  // when it failed (so a script learns why).
  if (parsed.id || !status) web_.send(id, makeMessage(encodeReply(parsed.id, parsed.type, status)));
}

std::uint64_t ViewerServer::publishFrame(const FrameInputs& frame) {
  const std::uint64_t seq = ++frameSeq_;
  ++stats_.framesPublished;
  frame_ = makeMessage(encodeFrame(frame, seq));
  web_.broadcastLatest(kFrameSlot, frame_);
  return seq;
}

void ViewerServer::publishStatus(Instant at, std::span<const DeviceStatusView> devices) {
  status_ = makeMessage(encodeStatus(at, devices));
  web_.broadcastLatest(kStatusSlot, status_);
}

void ViewerServer::publishEvent(const StripEvent& event) {
  ++stats_.eventsPublished;
  Message m = makeMessage(encodeEvent(event, ++eventSeq_));
  recent_.push_back(m);
  if (recent_.size() > kRecentEvents) recent_.pop_front();
  web_.broadcast(m);
}

void ViewerServer::publishDataView(const DataViewState& state) {
  dataView_ = makeMessage(encodeDataView(state));
  web_.broadcastLatest(kDataViewSlot, dataView_);
}

void ViewerServer::publishTrack(const TrackView& track) {
  track_ = makeMessage(encodeTrack(track));
  web_.broadcast(track_);
}

ViewerStats ViewerServer::stats() const {
  ViewerStats s = stats_;
  s.web = web_.stats();
  return s;
}

bool parseViewAddress(std::string_view text, WebServerConfig& config, std::string& error) {
  // A server may take port 0 (any free port).
  const auto endpoint = server::parseEndpoint(std::string(text), &error, true);
  if (!endpoint) return false;
  config.address = endpoint->first;
  config.port = endpoint->second;
  return true;
}

}  // namespace director::viewer

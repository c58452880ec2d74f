// SPDX-License-Identifier: MIT
/// @file
/// @brief The viewer's frame stream (docs/viewer-stream.md, protocol
///        "director-viewer" version 1): the JSON messages the server sends
///        over the WebSocket, and the requests a page or a script sends back.
///
/// Everything a viewer draws is in these messages, so the page is one
/// client of the stream and a script is another. Encoding is pure (no I/O,
/// no clock): the caller says what the frame holds and when it is.
///
/// Times (`t`, `start`, `end`) are seconds on the sender's steady timeline
/// (the animation frames' `t`), except in DataView, where they are seconds
/// into the recording. Positions are cm in the body model's world frame
/// (X toward the screen, Y to the user's left, Z up) for the subject, and
/// on the stage for creatures (docs/director.md § Frames).
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "core/body/skeleton.hpp"
#include "core/creatures/animation.hpp"
#include "core/device/vocabulary.hpp"
#include "core/director/controller.hpp"
#include "core/segment/segmenter.hpp"
#include "core/status.hpp"

namespace director::viewer {

inline constexpr std::string_view kProtocolName = "director-viewer";
inline constexpr int kProtocolVersion = 1;

enum class ViewerMode : std::uint8_t {
  Live,      ///< a running system: frames, status, the strip, typed utterances
  DataView,  ///< a recording played on the body (thesis 3.4.2): play, pause, seek, ...
};
[[nodiscard]] std::string_view viewerModeName(ViewerMode mode);

/// The first message on every connection.
struct HelloInfo {
  ViewerMode mode = ViewerMode::Live;
  std::string title;     ///< what is being shown ("rig 'thesis'", a file name)
  double rateHz = 60.0;  ///< the frame rate the server aims at
};

/// One device's line of the status message: what the device layer reports
/// (rig::DeviceStatus) in the one device vocabulary, without device knowledge.
struct DeviceStatusView {
  std::string name;        ///< "flock", "glove-left", ...
  std::string state;       ///< the driver's own state name
  double rateHz = 0.0;     ///< records per second delivered over the last window
  double nominalHz = 0.0;  ///< what the device should deliver (0: unknown)
  device::Counters counters;
  bool stale = false;
};

/// The segmenter's state behind a frame: its latest attention sample, the
/// model and threshold, the open segment.
struct EnergyView {
  segment::AttentionModel model = segment::AttentionModel::KineticEnergy;
  double threshold = 20.0;
  segment::EnergySample sample;
  std::optional<segment::JointPair> openPair;
  std::optional<Instant> openSince;
};
/// The view of a running segmenter.
[[nodiscard]] EnergyView energyOf(const segment::Segmenter& segmenter);

/// What one frame message carries. Pointers are borrowed for the call.
struct FrameInputs {
  Instant at{};
  const body::BodyFrame* body = nullptr;             ///< the latest body-model update
  const EnergyView* energy = nullptr;                ///< colours the subject, feeds the plots
  const creatures::AnimationFrame* stage = nullptr;  ///< this process's animation engine
  /// Frames of other animation engines, as frameToJson lines (the frames a
  /// `director bee` process streams after `frames on`).
  std::span<const std::string> stageJson;
  std::optional<double> position;  ///< DataView: seconds into the recording
};

/// An item of the strip of utterances, segments and bee commands.
struct StripEvent {
  enum class Kind : std::uint8_t { Utterance, Segment, Command, Decision };
  Kind kind = Kind::Decision;
  Instant at{};     ///< when it happened (the decision's instant, a segment's end)
  Instant start{};  ///< utterance and segment: the interval it covers
  Instant end{};
  std::string text;      ///< the words, the bee line, or the decision's note
  std::string pair;      ///< segment: the joint pair; command: the rule
  std::string detail;    ///< command: the bee's reply; decision: its kind
  double peak = 0.0;     ///< segment: the peak energy
  std::uint64_t id = 0;  ///< segment id, decision index
};
[[nodiscard]] std::string_view stripKindName(StripEvent::Kind kind);
[[nodiscard]] StripEvent utteranceEvent(const control::Utterance& utterance, Instant at);
[[nodiscard]] StripEvent segmentEvent(const segment::Segment& segment);
/// A decision as strip items: the decision itself, then one Command per
/// bee line it sent (data lines are counted in the decision, not listed).
[[nodiscard]] std::vector<StripEvent> decisionEvents(const control::Decision& decision);

/// DataView's player state.
struct DataViewState {
  std::string file;
  double durationS = 0.0;
  std::size_t frames = 0;
  bool playing = false;
  double positionS = 0.0;
  double speed = 1.0;
  bool loop = false;
  segment::AttentionModel model = segment::AttentionModel::KineticEnergy;
  double threshold = 20.0;
};

/// A kept segment in DataView's track (times in recording seconds).
struct SegmentView {
  std::uint64_t id = 0;
  segment::JointPair pair = segment::JointPair::Shoulder;
  double startS = 0.0;
  double endS = 0.0;
  double peak = 0.0;
};

[[nodiscard]] std::string encodeHello(const HelloInfo& hello);
[[nodiscard]] std::string encodeFrame(const FrameInputs& frame, std::uint64_t sequence);
[[nodiscard]] std::string encodeStatus(Instant at, std::span<const DeviceStatusView> devices);
[[nodiscard]] std::string encodeEvent(const StripEvent& event, std::uint64_t sequence);
[[nodiscard]] std::string encodeDataView(const DataViewState& state);
/// DataView's track: one attention model over the whole recording, its
/// four streams sampled at `t` (recording seconds, at most kTrackPoints)
/// and the segments it keeps.
struct TrackView {
  segment::AttentionModel model = segment::AttentionModel::KineticEnergy;
  double threshold = 20.0;
  std::vector<double> t;
  std::array<std::vector<double>, segment::kJointPairCount> streams;
  std::vector<SegmentView> segments;
};
inline constexpr std::size_t kTrackPoints = 2000;
[[nodiscard]] std::string encodeTrack(const TrackView& track);
/// The answer to a request that carried an id (ok, or the reason).
[[nodiscard]] std::string encodeReply(std::optional<std::int64_t> id, std::string_view request,
                                      const Status& status);

/// A request from a page or a script.
struct Request {
  enum class Type : std::uint8_t { Utterance, Play, Pause, Seek, Speed, Loop, Model };
  Type type = Type::Utterance;
  std::optional<std::int64_t> id;  ///< echoed in the reply
  std::string text;                ///< utterance
  double number = 0.0;             ///< seek: position (s); speed: factor
  bool on = false;                 ///< loop
  segment::AttentionModel model = segment::AttentionModel::KineticEnergy;
};
[[nodiscard]] std::string_view requestTypeName(Request::Type type);

/// Parses one request message. A bad one gives the reason (which field,
/// what was expected) and, when the message had one, its id, so the reply
/// can name it.
struct ParsedRequest {
  std::optional<Request> request;
  Status status;
  std::optional<std::int64_t> id;
  std::string type;  ///< as sent, for the reply
};
[[nodiscard]] ParsedRequest parseRequest(std::string_view text);

/// Upper bounds of a request: utterances are short text.
inline constexpr std::size_t kMaxUtteranceChars = 1000;
inline constexpr double kMaxSpeed = 64.0;

}  // namespace director::viewer

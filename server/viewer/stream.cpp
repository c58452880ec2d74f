// SPDX-License-Identifier: MIT
/// @file
/// @brief Encoding the viewer's frame messages as JSON and parsing the page's requests, each bad
///        request named with its reason (stream.hpp, docs/viewer-stream.md).
#include "server/viewer/stream.hpp"

#include <algorithm>
#include <cmath>

#include <nlohmann/json.hpp>

#include "core/body/figure.hpp"
#include "server/viewer/json_writer.hpp"

namespace director::viewer {
namespace {

constexpr int kCm = 2;   // 0.1 mm
constexpr int kDeg = 2;  // 0.01°
constexpr int kSec = 6;  // 1 µs
constexpr int kEnergy = 4;
constexpr int kUnit = 4;  // unit-vector components

constexpr std::array<segment::AttentionModel, 4> kModels{
    segment::AttentionModel::KineticEnergy, segment::AttentionModel::Momentum,
    segment::AttentionModel::Power, segment::AttentionModel::PositionKineticEnergy};

std::string_view stalePart(body::Part p) {
  return body::partName(p);
}

std::optional<segment::JointPair> pairOfJoint(body::FigureJoint j) {
  switch (j) {
    case body::FigureJoint::Shoulder:
      return segment::JointPair::Shoulder;
    case body::FigureJoint::Elbow:
      return segment::JointPair::Elbow;
    case body::FigureJoint::Wrist:
      return segment::JointPair::Wrist;
    case body::FigureJoint::Finger:
      return segment::JointPair::Finger;
    case body::FigureJoint::None:
      break;
  }
  return std::nullopt;
}

/// The red intensity of a figure segment: its side's filtered stream of the
/// joint that moves it, over the threshold, clamped to 0..1 (the colour
/// motion map of docs/director.md, per figure segment).
double segmentEnergy(std::size_t segment, const EnergyView* energy) {
  if (energy == nullptr || !(energy->threshold > 0)) return 0.0;
  const auto pair = pairOfJoint(body::figureSegmentJoint(segment));
  if (!pair) return 0.0;
  const auto side = static_cast<std::size_t>(body::figureSegmentSide(segment));
  const double v = energy->sample.channelFiltered[static_cast<std::size_t>(*pair)][side];
  return std::isfinite(v) ? std::clamp(v / energy->threshold, 0.0, 1.0) : 0.0;
}

void writeSubject(JsonWriter& w, const body::BodyFrame& f, const EnergyView* energy) {
  const body::Figure fig = body::figureOf(f);
  w.beginObject();
  w.key("seq").integer(static_cast<std::int64_t>(f.sequence));
  w.key("t").number(toSeconds(f.updatedAt), kSec);
  w.key("stale").beginArray();
  for (std::size_t p = 0; p < body::kPartCount; ++p) {
    if (f.stale & body::maskOf(static_cast<body::Part>(p)))
      w.string(stalePart(static_cast<body::Part>(p)));
  }
  w.endArray();
  w.key("segments").beginArray();
  for (std::size_t i = 0; i < body::kFigureSegmentCount; ++i) {
    const body::FigureSegment& s = fig.segments[i];
    if (!s.valid) continue;
    w.beginObject();
    w.key("name").string(body::figureSegmentName(i));
    w.key("from").vec3(s.fromCm, kCm);
    w.key("to").vec3(s.toCm, kCm);
    w.key("r").number(s.radiusCm, 2);
    w.key("energy").number(segmentEnergy(i, energy), 3);
    if (s.stale) w.key("stale").boolean(true);
    w.endObject();
  }
  w.endArray();
  w.key("head").beginObject();
  w.key("normal").vec3(fig.headNormal, kUnit);
  w.key("up").vec3(fig.headApproach, kUnit);
  w.endObject();
  w.key("gaze");
  if (fig.gazeValid) {
    w.beginObject();
    w.key("from").vec3(fig.gazeFromCm, kCm);
    w.key("dir").vec3(fig.gazeDirection, kUnit);
    w.endObject();
  } else {
    w.null();
  }
  w.key("angles").beginArray();
  for (double a : f.angleDeg) w.number(a, kDeg);
  w.endArray();
  w.key("torso").vec3(f.torsoEulerDeg, kDeg);
  w.endObject();
}

void writeEnergy(JsonWriter& w, const EnergyView& e) {
  w.beginObject();
  w.key("model").string(segment::attentionModelName(e.model));
  w.key("threshold").number(e.threshold, kEnergy);
  w.key("t").number(toSeconds(e.sample.at), kSec);
  w.key("streams").beginObject();
  for (std::size_t p = 0; p < segment::kJointPairCount; ++p)
    w.key(segment::jointPairName(static_cast<segment::JointPair>(p)))
        .number(e.sample.filtered[p], kEnergy);
  w.endObject();
  w.key("sides").beginObject();
  for (std::size_t p = 0; p < segment::kJointPairCount; ++p) {
    w.key(segment::jointPairName(static_cast<segment::JointPair>(p))).beginArray();
    w.number(e.sample.channelFiltered[p][0], kEnergy);
    w.number(e.sample.channelFiltered[p][1], kEnergy);
    w.endArray();
  }
  w.endObject();
  w.key("loudest").string(segment::jointPairName(e.sample.loudest));
  w.key("open");
  if (e.openPair) {
    w.beginObject();
    w.key("pair").string(segment::jointPairName(*e.openPair));
    w.key("since").number(e.openSince ? toSeconds(*e.openSince) : NAN, kSec);
    w.endObject();
  } else {
    w.null();
  }
  w.endObject();
}

void writeTyped(JsonWriter& w, std::string_view type) {
  w.beginObject();
  w.key("type").string(type);
  w.key("v").integer(kProtocolVersion);
}

}  // namespace

std::string_view viewerModeName(ViewerMode mode) {
  return mode == ViewerMode::DataView ? "dataview" : "live";
}

EnergyView energyOf(const segment::Segmenter& segmenter) {
  EnergyView e;
  e.model = segmenter.config().model;
  e.threshold = segmenter.config().thresholdValue();
  e.sample = segmenter.last();
  e.openPair = segmenter.openPair();
  e.openSince = segmenter.openSince();
  return e;
}

std::string_view stripKindName(StripEvent::Kind kind) {
  switch (kind) {
    case StripEvent::Kind::Utterance:
      return "utterance";
    case StripEvent::Kind::Segment:
      return "segment";
    case StripEvent::Kind::Command:
      return "command";
    case StripEvent::Kind::Decision:
      return "decision";
  }
  return "decision";
}

StripEvent utteranceEvent(const control::Utterance& u, Instant at) {
  StripEvent e;
  e.kind = StripEvent::Kind::Utterance;
  e.at = at;
  e.start = u.start;
  e.end = u.end;
  e.text = u.text();
  return e;
}

StripEvent segmentEvent(const segment::Segment& s) {
  StripEvent e;
  e.kind = StripEvent::Kind::Segment;
  e.at = s.end;
  e.start = s.start;
  e.end = s.end;
  e.pair = std::string(segment::jointPairName(s.pair));
  e.peak = s.peakEnergy;
  e.id = s.id;
  e.text = std::string(segment::jointPairName(s.pair)) + " segment";
  return e;
}

std::vector<StripEvent> decisionEvents(const control::Decision& d) {
  std::vector<StripEvent> out;
  StripEvent e;
  e.kind = StripEvent::Kind::Decision;
  e.at = d.at;
  e.id = d.index;
  e.pair = d.rule;
  e.detail = std::string(control::decisionKindName(d.kind));
  e.text = d.note;
  if (d.utterance) {
    e.start = d.utterance->start;
    e.end = d.utterance->end;
  }
  out.push_back(e);
  // `sent` lists the motor commands and `replies` has one entry for each,
  // plus one for every data line the bee refused (those come first: data
  // lines go out before the commands that use them).
  const std::size_t refusedData = d.replies.size() - std::min(d.replies.size(), d.sent.size());
  for (std::size_t i = 0; i < d.sent.size(); ++i) {
    StripEvent c;
    c.kind = StripEvent::Kind::Command;
    c.at = d.at;
    c.id = d.index;
    c.text = d.sent[i];
    c.pair = d.rule;
    const std::size_t reply = refusedData + i;
    c.detail = reply < d.replies.size() ? d.replies[reply] : std::string();
    out.push_back(std::move(c));
  }
  return out;
}

std::string encodeHello(const HelloInfo& h) {
  JsonWriter w(4096);
  writeTyped(w, "hello");
  w.key("protocol").string(kProtocolName);
  w.key("version").integer(kProtocolVersion);
  w.key("mode").string(viewerModeName(h.mode));
  w.key("title").string(h.title);
  w.key("rateHz").number(h.rateHz, 3);
  w.key("dofs").beginArray();
  for (std::size_t d = 0; d < body::kDofCount; ++d)
    w.string(body::dofName(static_cast<body::Dof>(d)));
  w.endArray();
  w.key("parts").beginArray();
  for (std::size_t p = 0; p < body::kPartCount; ++p)
    w.string(body::partName(static_cast<body::Part>(p)));
  w.endArray();
  w.key("pairs").beginArray();
  for (std::size_t p = 0; p < segment::kJointPairCount; ++p)
    w.string(segment::jointPairName(static_cast<segment::JointPair>(p)));
  w.endArray();
  w.key("models").beginArray();
  for (auto m : kModels) w.string(segment::attentionModelName(m));
  w.endArray();
  w.key("segments").beginArray();
  for (std::size_t i = 0; i < body::kFigureSegmentCount; ++i) w.string(body::figureSegmentName(i));
  w.endArray();
  w.endObject();
  return w.take();
}

std::string encodeFrame(const FrameInputs& in, std::uint64_t sequence) {
  JsonWriter w(16384);
  writeTyped(w, "frame");
  w.key("seq").integer(static_cast<std::int64_t>(sequence));
  w.key("t").number(toSeconds(in.at), kSec);
  if (in.position) w.key("position").number(*in.position, kSec);
  w.key("subject");
  if (in.body) {
    writeSubject(w, *in.body, in.energy);
  } else {
    w.null();
  }
  w.key("energy");
  if (in.energy) {
    writeEnergy(w, *in.energy);
  } else {
    w.null();
  }
  w.key("stages").beginArray();
  if (in.stage) w.raw(creatures::frameToJson(*in.stage));
  for (const std::string& json : in.stageJson) w.raw(json);
  w.endArray();
  w.endObject();
  return w.take();
}

std::string encodeStatus(Instant at, std::span<const DeviceStatusView> devices) {
  JsonWriter w(256 + 200 * devices.size());
  writeTyped(w, "status");
  w.key("t").number(toSeconds(at), kSec);
  w.key("devices").beginArray();
  for (const DeviceStatusView& d : devices) {
    w.beginObject();
    w.key("name").string(d.name);
    w.key("state").string(d.state);
    w.key("rateHz").number(d.rateHz, 2);
    w.key("nominalHz").number(d.nominalHz, 2);
    const auto count = [&](const char* key, std::uint64_t v) {
      w.key(key).integer(static_cast<std::int64_t>(v));
    };
    count("records", d.counters.records);
    count("lost", d.counters.recordsLost);
    count("resyncs", d.counters.resyncs);
    count("discardedBytes", d.counters.bytesDiscarded);
    count("resets", d.counters.reinitialisations);
    count("watchdog", d.counters.watchdogExpiries);
    w.key("stale").boolean(d.stale);
    w.endObject();
  }
  w.endArray();
  w.endObject();
  return w.take();
}

std::string encodeEvent(const StripEvent& e, std::uint64_t sequence) {
  JsonWriter w(512);
  writeTyped(w, "event");
  w.key("seq").integer(static_cast<std::int64_t>(sequence));
  w.key("kind").string(stripKindName(e.kind));
  w.key("t").number(toSeconds(e.at), kSec);
  w.key("text").string(e.text);
  switch (e.kind) {
    case StripEvent::Kind::Utterance:
      w.key("start").number(toSeconds(e.start), kSec);
      w.key("end").number(toSeconds(e.end), kSec);
      break;
    case StripEvent::Kind::Segment:
      w.key("start").number(toSeconds(e.start), kSec);
      w.key("end").number(toSeconds(e.end), kSec);
      w.key("pair").string(e.pair);
      w.key("peak").number(e.peak, kEnergy);
      w.key("id").integer(static_cast<std::int64_t>(e.id));
      break;
    case StripEvent::Kind::Command:
      w.key("rule").string(e.pair);
      w.key("reply").string(e.detail);
      w.key("decision").integer(static_cast<std::int64_t>(e.id));
      break;
    case StripEvent::Kind::Decision:
      w.key("decision").string(e.detail);
      w.key("rule").string(e.pair);
      w.key("index").integer(static_cast<std::int64_t>(e.id));
      break;
  }
  w.endObject();
  return w.take();
}

std::string encodeDataView(const DataViewState& s) {
  JsonWriter w(512);
  writeTyped(w, "dataview");
  w.key("file").string(s.file);
  w.key("duration").number(s.durationS, kSec);
  w.key("frames").integer(static_cast<std::int64_t>(s.frames));
  w.key("playing").boolean(s.playing);
  w.key("position").number(s.positionS, kSec);
  w.key("speed").number(s.speed, 4);
  w.key("loop").boolean(s.loop);
  w.key("model").string(segment::attentionModelName(s.model));
  w.key("threshold").number(s.threshold, kEnergy);
  w.endObject();
  return w.take();
}

std::string encodeTrack(const TrackView& track) {
  JsonWriter w(512 + 64 * track.t.size() + 120 * track.segments.size());
  writeTyped(w, "track");
  w.key("model").string(segment::attentionModelName(track.model));
  w.key("threshold").number(track.threshold, kEnergy);
  w.key("t").beginArray();
  for (double t : track.t) w.number(t, 3);
  w.endArray();
  w.key("streams").beginObject();
  for (std::size_t p = 0; p < segment::kJointPairCount; ++p) {
    w.key(segment::jointPairName(static_cast<segment::JointPair>(p))).beginArray();
    for (double v : track.streams[p]) w.number(v, 3);
    w.endArray();
  }
  w.endObject();
  w.key("segments").beginArray();
  for (const SegmentView& s : track.segments) {
    w.beginObject();
    w.key("id").integer(static_cast<std::int64_t>(s.id));
    w.key("pair").string(segment::jointPairName(s.pair));
    w.key("start").number(s.startS, kSec);
    w.key("end").number(s.endS, kSec);
    w.key("peak").number(s.peak, kEnergy);
    w.endObject();
  }
  w.endArray();
  w.endObject();
  return w.take();
}

std::string encodeReply(std::optional<std::int64_t> id, std::string_view request,
                        const Status& status) {
  JsonWriter w(256);
  writeTyped(w, "reply");
  w.key("id");
  if (id) {
    w.integer(*id);
  } else {
    w.null();
  }
  w.key("request").string(request);
  w.key("ok").boolean(static_cast<bool>(status));
  if (!status) w.key("reason").string(status.reason());
  w.endObject();
  return w.take();
}

std::string_view requestTypeName(Request::Type type) {
  switch (type) {
    case Request::Type::Utterance:
      return "utterance";
    case Request::Type::Play:
      return "play";
    case Request::Type::Pause:
      return "pause";
    case Request::Type::Seek:
      return "seek";
    case Request::Type::Speed:
      return "speed";
    case Request::Type::Loop:
      return "loop";
    case Request::Type::Model:
      return "model";
  }
  return "utterance";
}

ParsedRequest parseRequest(std::string_view text) {
  ParsedRequest out;
  const nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  const auto fail = [&](std::string reason) {
    out.status = {Errc::InvalidArgument, std::move(reason)};
    return out;
  };
  if (j.is_discarded()) return fail("not JSON");
  if (!j.is_object()) return fail("expected a JSON object with a \"type\"");
  if (const auto id = j.find("id"); id != j.end()) {
    if (!id->is_number_integer()) return fail("\"id\" must be an integer");
    out.id = id->get<std::int64_t>();
  }
  const auto type = j.find("type");
  if (type == j.end() || !type->is_string()) return fail("expected a string \"type\"");
  out.type = type->get<std::string>();
  Request r;
  r.id = out.id;
  const auto number = [&](const char* field, double& v) -> bool {
    const auto f = j.find(field);
    if (f == j.end() || !f->is_number()) return false;
    v = f->get<double>();
    return std::isfinite(v);
  };
  if (out.type == "utterance") {
    r.type = Request::Type::Utterance;
    const auto t = j.find("text");
    if (t == j.end() || !t->is_string()) return fail("utterance: expected a string \"text\"");
    r.text = t->get<std::string>();
    if (r.text.size() > kMaxUtteranceChars)
      return fail("utterance: text longer than " + std::to_string(kMaxUtteranceChars) +
                  " characters");
    if (r.text.find_first_not_of(" \t\r\n") == std::string::npos)
      return fail("utterance: the text is empty");
  } else if (out.type == "play") {
    r.type = Request::Type::Play;
  } else if (out.type == "pause") {
    r.type = Request::Type::Pause;
  } else if (out.type == "seek") {
    r.type = Request::Type::Seek;
    if (!number("position", r.number) || r.number < 0)
      return fail("seek: expected \"position\", seconds from the start (a number >= 0)");
  } else if (out.type == "speed") {
    r.type = Request::Type::Speed;
    if (!number("factor", r.number) || !(r.number > 0) || r.number > kMaxSpeed)
      return fail("speed: expected \"factor\", a number above 0 and at most " +
                  std::to_string(static_cast<int>(kMaxSpeed)));
  } else if (out.type == "loop") {
    r.type = Request::Type::Loop;
    const auto on = j.find("on");
    if (on == j.end() || !on->is_boolean()) return fail("loop: expected a boolean \"on\"");
    r.on = on->get<bool>();
  } else if (out.type == "model") {
    r.type = Request::Type::Model;
    const auto name = j.find("name");
    if (name == j.end() || !name->is_string()) return fail("model: expected a string \"name\"");
    const auto model = segment::parseAttentionModel(name->get<std::string>());
    if (!model)
      return fail("model: unknown attention model '" + name->get<std::string>() +
                  "' (kinetic-energy, momentum, power, position-kinetic-energy)");
    r.model = *model;
  } else {
    return fail("unknown request type '" + out.type +
                "' (utterance, play, pause, seek, speed, loop, model)");
  }
  out.request = std::move(r);
  out.status = Status::ok();
  return out;
}

}  // namespace director::viewer

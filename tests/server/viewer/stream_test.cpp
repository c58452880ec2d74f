// SPDX-License-Identifier: MIT
/// @file
/// @brief The frame stream's messages (docs/viewer-stream.md), read back with an independent JSON
///        parser: the hello names the protocol and the vocabulary, a frame carries the subject's
///        figure coloured by the segmenter's streams, the energy block, the creatures of every
///        animation engine; status, strip events, DataView's state and segment list; requests
///        parsed with a reason for each bad field.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include <nlohmann/json.hpp>

#include "core/body/figure.hpp"
#include "core/body/kinematics.hpp"
#include "core/creatures/bee.hpp"
#include "server/viewer/json_writer.hpp"
#include "server/viewer/stream.hpp"

namespace director::viewer {
namespace {

using Json = nlohmann::json;
using segment::JointPair;

Json parsed(const std::string& text) {
  Json j = Json::parse(text, nullptr, false);
  EXPECT_FALSE(j.is_discarded()) << text.substr(0, 200);
  return j;
}

body::BodyFrame standingFrame() {
  body::Posture p;
  p.torsoPositionCm = body::Vec3(60, 0, 0);
  p.angle(body::Dof::LeftShoulderElevation) = 40.0;
  body::BodyFrame f;
  body::fillFrame(body::canonicalPosture(p),
                  body::forwardKinematics(p, body::BodyDimensions::fromStature(175)), f);
  f.sequence = 7;
  f.updatedAt = kTimeZero + std::chrono::milliseconds(2500);
  return f;
}

const Json* findNamed(const Json& array, std::string_view name) {
  for (const Json& e : array) {
    if (e.value("name", "") == name) return &e;
  }
  return nullptr;
}

TEST(JsonWriter, WritesCommasEscapesAndNullForNonFinite) {
  JsonWriter w;
  w.beginObject();
  w.key("a").number(1.23456, 2);
  w.key("b").beginArray().number(-0.001, 2).number(std::numeric_limits<double>::quiet_NaN(), 2);
  w.integer(-5).endArray();
  w.key("s").string("say \"fly\"\n\\ \x01");
  w.key("e").beginObject().endObject();
  w.endObject();
  EXPECT_EQ(w.str(), R"({"a":1.23,"b":[0.00,null,-5],"s":"say \"fly\"\n\\ \u0001","e":{}})");
  EXPECT_EQ(parsed(w.str())["s"], "say \"fly\"\n\\ \x01");
}

TEST(Stream, HelloNamesTheProtocolVersionAndVocabulary) {
  const Json h = parsed(encodeHello({ViewerMode::DataView, "session.bodydata", 60.0}));
  EXPECT_EQ(h["type"], "hello");
  EXPECT_EQ(h["protocol"], "director-viewer");
  EXPECT_EQ(h["version"], kProtocolVersion);
  EXPECT_EQ(h["mode"], "dataview");
  EXPECT_EQ(h["title"], "session.bodydata");
  ASSERT_EQ(h["dofs"].size(), body::kDofCount);
  EXPECT_EQ(h["dofs"][0], "left.shoulder.elevation");
  EXPECT_EQ(h["pairs"], Json({"shoulder", "elbow", "wrist", "finger"}));
  EXPECT_EQ(h["segments"].size(), body::kFigureSegmentCount);
  EXPECT_EQ(h["models"].size(), 4U);
}

TEST(Stream, AFrameCarriesTheFigureColouredByEnergyAndTheCreatures) {
  const body::BodyFrame f = standingFrame();
  EnergyView e;
  e.threshold = 20.0;
  e.sample.at = f.updatedAt;
  e.sample.channelFiltered[static_cast<std::size_t>(JointPair::Shoulder)] = {10.0, 40.0};
  e.sample.channelFiltered[static_cast<std::size_t>(JointPair::Finger)] = {5.0, 0.0};
  e.sample.filtered[static_cast<std::size_t>(JointPair::Shoulder)] = 50.0;
  e.sample.loudest = JointPair::Shoulder;
  e.openPair = JointPair::Shoulder;
  e.openSince = kTimeZero + std::chrono::seconds(2);
  creatures::Bee bee;
  creatures::Animator animator;
  animator.add(bee);
  const creatures::AnimationFrame& stage = animator.cycle(f.updatedAt);
  const std::vector<std::string> remote{R"({"cycle":1,"t":2.5,"creatures":[]})"};
  FrameInputs in;
  in.at = f.updatedAt;
  in.body = &f;
  in.energy = &e;
  in.stage = &stage;
  in.stageJson = remote;
  const Json j = parsed(encodeFrame(in, 42));
  EXPECT_EQ(j["type"], "frame");
  EXPECT_EQ(j["v"], kProtocolVersion);
  EXPECT_EQ(j["seq"], 42);
  EXPECT_DOUBLE_EQ(j["t"].get<double>(), 2.5);
  EXPECT_FALSE(j.contains("position"));
  const Json& subject = j["subject"];
  EXPECT_EQ(subject["seq"], 7);
  EXPECT_EQ(subject["segments"].size(), body::kFigureSegmentCount);  // all valid
  const Json* arm = findNamed(subject["segments"], "left.upperarm");
  ASSERT_NE(arm, nullptr);
  EXPECT_NEAR((*arm)["from"][0].get<double>(), f.position(body::Point::LeftShoulder).x(), 0.005);
  EXPECT_NEAR((*arm)["to"][2].get<double>(), f.position(body::Point::LeftElbow).z(), 0.005);
  // Red intensity = the side's stream / threshold, clamped.
  EXPECT_DOUBLE_EQ((*arm)["energy"].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ((*findNamed(subject["segments"], "right.upperarm"))["energy"].get<double>(),
                   1.0);
  EXPECT_DOUBLE_EQ((*findNamed(subject["segments"], "left.fore.2"))["energy"].get<double>(), 0.25);
  EXPECT_DOUBLE_EQ((*findNamed(subject["segments"], "spine"))["energy"].get<double>(), 0.0);
  EXPECT_DOUBLE_EQ((*findNamed(subject["segments"], "left.forearm"))["energy"].get<double>(), 0.0);
  ASSERT_EQ(subject["angles"].size(), body::kDofCount);
  EXPECT_DOUBLE_EQ(subject["angles"][0].get<double>(), 40.0);
  EXPECT_TRUE(subject["gaze"].is_object());
  EXPECT_EQ(subject["stale"], Json::array());
  const Json& energy = j["energy"];
  EXPECT_EQ(energy["model"], "kinetic-energy");
  EXPECT_DOUBLE_EQ(energy["streams"]["shoulder"].get<double>(), 50.0);
  EXPECT_DOUBLE_EQ(energy["sides"]["shoulder"][1].get<double>(), 40.0);
  EXPECT_EQ(energy["open"]["pair"], "shoulder");
  EXPECT_DOUBLE_EQ(energy["open"]["since"].get<double>(), 2.0);
  ASSERT_EQ(j["stages"].size(), 2U);
  EXPECT_EQ(j["stages"][0]["creatures"][0]["name"], "bee");
  EXPECT_EQ(j["stages"][1]["cycle"], 1);
}

TEST(Stream, MissingPartsAreLeftOutAndStalePartsNamed) {
  body::BodyFrame f = standingFrame();
  f.position(body::Point::RightElbow) =
      body::Vec3::Constant(std::numeric_limits<double>::quiet_NaN());
  f.stale = body::kMaskRA | body::kMaskEYE;
  FrameInputs in;
  in.body = &f;
  in.position = 1.25;
  const Json j = parsed(encodeFrame(in, 1));
  EXPECT_DOUBLE_EQ(j["position"].get<double>(), 1.25);
  EXPECT_EQ(j["subject"]["stale"], Json({"RA", "EYE"}));
  EXPECT_EQ(findNamed(j["subject"]["segments"], "right.upperarm"), nullptr);
  EXPECT_EQ((*findNamed(j["subject"]["segments"], "right.palm"))["stale"], true);
  EXPECT_TRUE(j["energy"].is_null());
  EXPECT_EQ(j["stages"], Json::array());
  FrameInputs none;
  EXPECT_TRUE(parsed(encodeFrame(none, 2))["subject"].is_null());
}

TEST(Stream, StatusEventsDataViewAndSegments) {
  std::vector<DeviceStatusView> devices(2);
  devices[0] = {"flock", "running", 99.5, 100, {}, false};
  devices[0].counters.records = 1000;
  devices[0].counters.recordsLost = 2;
  devices[0].counters.resyncs = 1;
  devices[1] = {"glove-left", "streaming", 0, 85, {}, true};
  devices[1].counters.reinitialisations = 3;
  devices[1].counters.watchdogExpiries = 1;
  const Json s = parsed(encodeStatus(kTimeZero + std::chrono::seconds(3), devices));
  EXPECT_EQ(s["type"], "status");
  ASSERT_EQ(s["devices"].size(), 2U);
  EXPECT_EQ(s["devices"][0]["name"], "flock");
  EXPECT_DOUBLE_EQ(s["devices"][0]["rateHz"].get<double>(), 99.5);
  EXPECT_EQ(s["devices"][0]["lost"], 2);
  EXPECT_EQ(s["devices"][0]["resyncs"], 1);
  EXPECT_EQ(s["devices"][1]["resets"], 3);
  EXPECT_EQ(s["devices"][1]["watchdog"], 1);
  EXPECT_EQ(s["devices"][1]["stale"], true);

  control::Decision d;
  d.index = 4;
  d.at = kTimeZero + std::chrono::seconds(15);
  d.kind = control::DecisionKind::Fused;
  d.rule = "fly like this";
  d.note = "gesture: finger segment";
  d.dataLines = 2;
  d.sent = {"bounce 30 0.5 0.5 0.5 0.5", "control 5 wings finger"};
  d.replies = {"ok", "error control: no data"};
  const auto events = decisionEvents(d);
  ASSERT_EQ(events.size(), 3U);
  const Json decision = parsed(encodeEvent(events[0], 9));
  EXPECT_EQ(decision["kind"], "decision");
  EXPECT_EQ(decision["decision"], "fused");
  EXPECT_EQ(decision["rule"], "fly like this");
  EXPECT_EQ(decision["seq"], 9);
  const Json control = parsed(encodeEvent(events[2], 10));
  EXPECT_EQ(control["kind"], "command");
  EXPECT_EQ(control["text"], "control 5 wings finger");
  EXPECT_EQ(control["reply"], "error control: no data");
  EXPECT_DOUBLE_EQ(control["t"].get<double>(), 15.0);

  segment::Segment seg;
  seg.id = 3;
  seg.pair = JointPair::Finger;
  seg.start = kTimeZero + std::chrono::milliseconds(10270);
  seg.end = kTimeZero + std::chrono::seconds(15);
  seg.peakEnergy = 109.9;
  const Json segment = parsed(encodeEvent(segmentEvent(seg), 11));
  EXPECT_EQ(segment["pair"], "finger");
  EXPECT_DOUBLE_EQ(segment["start"].get<double>(), 10.27);
  EXPECT_EQ(segment["id"], 3);

  control::Utterance u;
  u.words = {{"fly", kTimeZero + std::chrono::seconds(2), kTimeZero + std::chrono::seconds(3)}};
  u.start = u.words[0].start;
  u.end = u.words[0].end;
  const Json utterance = parsed(encodeEvent(utteranceEvent(u, u.end), 12));
  EXPECT_EQ(utterance["kind"], "utterance");
  EXPECT_EQ(utterance["text"], "fly");

  DataViewState state;
  state.file = "a.bodydata";
  state.durationS = 7.5;
  state.frames = 750;
  state.playing = true;
  state.positionS = 2.0;
  state.speed = 0.5;
  state.model = segment::AttentionModel::Power;
  state.threshold = 200;
  const Json dv = parsed(encodeDataView(state));
  EXPECT_EQ(dv["model"], "power");
  EXPECT_EQ(dv["frames"], 750);
  EXPECT_DOUBLE_EQ(dv["speed"].get<double>(), 0.5);
  TrackView track;
  track.t = {0.0, 0.5};
  track.streams[0] = {1.0, 30.0};
  track.streams[1] = {0.0, 0.0};
  track.streams[2] = {0.0, 0.0};
  track.streams[3] = {0.0, 2.0};
  track.segments = {{1, JointPair::Shoulder, 1.0, 4.5, 80.0}};
  const Json tr = parsed(encodeTrack(track));
  EXPECT_EQ(tr["type"], "track");
  EXPECT_EQ(tr["model"], "kinetic-energy");
  EXPECT_EQ(tr["t"], Json({0.0, 0.5}));
  EXPECT_DOUBLE_EQ(tr["streams"]["shoulder"][1].get<double>(), 30.0);
  EXPECT_DOUBLE_EQ(tr["streams"]["finger"][1].get<double>(), 2.0);
  EXPECT_EQ(tr["segments"][0]["pair"], "shoulder");
  EXPECT_DOUBLE_EQ(tr["segments"][0]["end"].get<double>(), 4.5);
}

TEST(Stream, RequestsParseAndBadOnesSayWhy) {
  auto r = parseRequest(R"({"type":"utterance","text":"fly like this","id":3})");
  ASSERT_TRUE(r.request) << r.status.reason();
  EXPECT_EQ(r.request->type, Request::Type::Utterance);
  EXPECT_EQ(r.request->text, "fly like this");
  EXPECT_EQ(r.id, 3);
  r = parseRequest(R"({"type":"seek","position":2.5})");
  ASSERT_TRUE(r.request);
  EXPECT_DOUBLE_EQ(r.request->number, 2.5);
  r = parseRequest(R"({"type":"model","name":"momentum"})");
  ASSERT_TRUE(r.request);
  EXPECT_EQ(r.request->model, segment::AttentionModel::Momentum);
  EXPECT_TRUE(parseRequest(R"({"type":"loop","on":true})").request->on);
  EXPECT_TRUE(parseRequest(R"({"type":"play"})").request);

  const auto why = [](const char* text) { return parseRequest(text).status.reason(); };
  EXPECT_EQ(why("fly"), "not JSON");
  EXPECT_EQ(why("[1]"), "expected a JSON object with a \"type\"");
  EXPECT_EQ(why(R"({"type":"utterance"})"), "utterance: expected a string \"text\"");
  EXPECT_EQ(why(R"({"type":"utterance","text":"  "})"), "utterance: the text is empty");
  EXPECT_EQ(why(R"({"type":"seek","position":-1})"),
            "seek: expected \"position\", seconds from the start (a number >= 0)");
  EXPECT_EQ(why(R"({"type":"speed","factor":0})"),
            "speed: expected \"factor\", a number above 0 and at most 64");
  EXPECT_EQ(why(R"({"type":"model","name":"mass"})"),
            "model: unknown attention model 'mass' (kinetic-energy, momentum, power, "
            "position-kinetic-energy)");
  EXPECT_EQ(why(R"({"type":"jump"})"),
            "unknown request type 'jump' (utterance, play, pause, seek, speed, loop, model)");
  EXPECT_EQ(why(R"({"type":"play","id":"x"})"), "\"id\" must be an integer");
  const auto bad = parseRequest(R"({"type":"seek","id":8})");
  EXPECT_FALSE(bad.request);
  EXPECT_EQ(bad.id, 8);
  const Json reply = parsed(encodeReply(bad.id, bad.type, bad.status));
  EXPECT_EQ(reply["id"], 8);
  EXPECT_EQ(reply["request"], "seek");
  EXPECT_EQ(reply["ok"], false);
  EXPECT_EQ(parsed(encodeReply(std::nullopt, "play", Status::ok()))["ok"], true);
  EXPECT_EQ(why((R"({"type":"utterance","text":")" + std::string(1001, 'a') + "\"}").c_str()),
            "utterance: text longer than 1000 characters");
}

}  // namespace
}  // namespace director::viewer

// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements analyzer.hpp: the analyzer's series, its segmentation
///        of a region with the real segmenter, its protocol and its static
///        report.
#include "server/viewer/analyzer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <nlohmann/json.hpp>

#include "core/body/text.hpp"
#include "core/segment/segmenter_file.hpp"
#include "io/file.hpp"

namespace director::viewer {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;
using segment::JointPair;
using segment::Side;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct PartInfo {
  std::string_view name;
  body::Point point;
  body::Part part;     ///< whose staleness it follows
  int massIndex;       ///< into SegmenterConfig::mass, or -1
  double massOfOwn;    ///< otherwise: normalised to the upper arm
};
// Head and trunk: Winter's 8.1 % (head and neck) and 49.7 % of body mass
// over the upper arm's 2.8 % (the masses of SegmenterConfig::mass).
constexpr std::array<PartInfo, kAnalyzerPartCount> kParts{{
    {"left.upperarm", body::Point::LeftElbow, body::Part::LeftArm, 0, 0.0},
    {"left.forearm", body::Point::LeftWrist, body::Part::LeftArm, 1, 0.0},
    {"left.hand", body::Point::LeftPalm, body::Part::LeftArm, 2, 0.0},
    {"right.upperarm", body::Point::RightElbow, body::Part::RightArm, 0, 0.0},
    {"right.forearm", body::Point::RightWrist, body::Part::RightArm, 1, 0.0},
    {"right.hand", body::Point::RightPalm, body::Part::RightArm, 2, 0.0},
    {"head", body::Point::HeadCrown, body::Part::Head, -1, 8.1 / 2.8},
    {"torso", body::Point::TorsoCenter, body::Part::Torso, -1, 49.7 / 2.8},
}};

JointPair jointPair(std::size_t joint) {
  return static_cast<JointPair>(joint % segment::kJointPairCount);
}
Side jointSide(std::size_t joint) {
  return joint < segment::kJointPairCount ? Side::Left : Side::Right;
}

double rounded(double v, double scale = 1000.0) {
  return std::isfinite(v) ? std::round(v * scale) / scale : kNaN;
}

Json series(const std::vector<double>& v) {
  Json a = Json::array();
  for (double x : v) {
    if (std::isfinite(x))
      a.push_back(rounded(x));
    else
      a.push_back(nullptr);
  }
  return a;
}

Json pairsJson(const std::array<double, segment::kJointPairCount>& v) {
  Json o = Json::object();
  for (std::size_t p = 0; p < segment::kJointPairCount; ++p)
    o[std::string(segment::jointPairName(static_cast<JointPair>(p)))] = v[p];
  return o;
}

Json settingsObject(const segment::SegmenterConfig& c) {
  Json j = Json::object();
  j["segmenter"] = segment::kSegmenterFileVersion;
  j["model"] = std::string(segment::attentionModelName(c.model));
  j["threshold"] = c.thresholdValue();
  j["cutoff_hz"] = c.cutoffHz;
  j["min_length_s"] = segment::fileSeconds(c.minSegmentValue());
  j["max_length_s"] = segment::fileSeconds(c.maxSegment);
  j["velocity_span_ms"] = segment::fileSeconds(c.velocitySpan) * 1000.0;
  j["weights"] = pairsJson(c.inertia);
  j["masses"] = pairsJson(c.mass);
  return j;
}

/// The page's settings through the segmenter file's own parser (JSON is
/// YAML), so the page is held to exactly the file's rules.
Status settingsFrom(const Json& j, segment::SegmenterConfig* out) {
  if (!j.is_object()) return {Errc::InvalidArgument, "settings: expected an object"};
  Json s = j;
  if (!s.contains("segmenter")) s["segmenter"] = segment::kSegmenterFileVersion;
  segment::SegmenterConfig c;
  if (Status st = segment::parseSegmenterFile(s.dump(), "settings", &c); !st) return st;
  *out = c;
  return Status::ok();
}

/// Speeds over the velocity span: the reference is the latest frame at
/// least `span` older whose part was fresh, with none stale in between.
std::vector<double> partSpeeds(std::span<const body::BodyFrame> frames, const PartInfo& part,
                               Duration span) {
  std::vector<double> out(frames.size(), kNaN);
  std::size_t ref = 0;
  std::optional<std::size_t> lastStale;
  const body::PartMask mask = body::maskOf(part.part);
  for (std::size_t i = 0; i < frames.size(); ++i) {
    if (frames[i].stale & mask) {
      lastStale = i;
      continue;
    }
    const Instant horizon = frames[i].updatedAt - span;
    while (ref + 1 < i && frames[ref + 1].updatedAt <= horizon) ++ref;
    if (ref >= i || frames[ref].updatedAt > horizon) continue;
    if (lastStale && *lastStale >= ref) continue;
    const double dt = toSeconds(frames[i].updatedAt - frames[ref].updatedAt);
    out[i] = (frames[i].position(part.point) - frames[ref].position(part.point)).norm() / dt;
  }
  return out;
}

/// Bucket b covers frames [b·k, (b+1)·k).
struct Buckets {
  std::size_t size = 1;
  std::size_t count = 0;
};

std::vector<double> byMax(const std::vector<double>& v, const Buckets& b) {
  std::vector<double> out;
  out.reserve(b.count);
  for (std::size_t i = 0; i < b.count; ++i) {
    double m = kNaN;
    const std::size_t end = std::min(v.size(), (i + 1) * b.size);
    for (std::size_t j = i * b.size; j < end; ++j)
      if (std::isfinite(v[j]) && !(m >= v[j])) m = v[j];
    out.push_back(m);
  }
  return out;
}

std::vector<double> byFirst(const std::vector<double>& v, const Buckets& b) {
  std::vector<double> out;
  out.reserve(b.count);
  for (std::size_t i = 0; i < b.count; ++i) out.push_back(v[i * b.size]);
  return out;
}

Json reply(const Json& request, std::string_view type, const Status& status) {
  Json r = Json::object();
  r["type"] = "reply";
  r["v"] = kAnalyzerVersion;
  if (request.is_object() && request.contains("id") && request["id"].is_number_integer())
    r["id"] = request["id"];
  r["request"] = std::string(type);
  r["ok"] = status.isOk();
  if (!status) r["reason"] = status.reason();
  return r;
}

}  // namespace

std::string_view analyzerPartName(std::size_t part) {
  return part < kParts.size() ? kParts[part].name : std::string_view{};
}

std::string_view analyzerJointName(std::size_t joint) {
  return segment::pairChannelName(jointPair(joint), jointSide(joint));
}

std::size_t Analysis::keptCount() const {
  return static_cast<std::size_t>(
      std::count_if(segments.begin(), segments.end(), [](const auto& s) { return s.kept; }));
}

Status analyze(const LoadedRecording& recording, const segment::SegmenterConfig& config,
               double fromS, double toS, std::size_t points, Analysis* out) {
  if (points < 2 || points > kMaxAnalysisPoints)
    return {Errc::InvalidArgument,
            "points: expected 2 to " + std::to_string(kMaxAnalysisPoints)};
  if (!(fromS <= toS) || !std::isfinite(fromS) || !std::isfinite(toS))
    return {Errc::InvalidArgument, "region: expected [FROM, TO] seconds with FROM <= TO"};
  const auto& all = recording.frames;
  const auto secondsOf = [](const body::BodyFrame& f) { return toSeconds(f.updatedAt); };
  const auto first = std::lower_bound(all.begin(), all.end(), fromS,
                                      [&](const auto& f, double t) { return secondsOf(f) < t; });
  const auto last = std::upper_bound(all.begin(), all.end(), toS,
                                     [&](double t, const auto& f) { return t < secondsOf(f); });
  const std::span<const body::BodyFrame> frames(first, last);
  if (frames.size() < 2)
    return {Errc::InvalidArgument,
            body::text::printf("region: [%.3f, %.3f] s holds %zu frames of the recording (0 to "
                               "%.3f s); select at least two",
                               fromS, toS, frames.size(), recording.durationS())};

  Analysis a;
  a.config = config;
  a.fromS = fromS;
  a.toS = toS;
  a.frames = frames.size();
  const std::size_t n = frames.size();

  // The segmenter itself, as segmentRecording runs it, keeping each
  // frame's streams; and, for the joints' energy, a kinetic-energy one
  // with the same weights (the same run when that is the model).
  segment::Segmenter seg(config);
  segment::SegmenterConfig keConfig = config;
  keConfig.model = segment::AttentionModel::KineticEnergy;
  std::optional<segment::Segmenter> ke;
  if (config.model != segment::AttentionModel::KineticEnergy) ke.emplace(keConfig);
  const auto add = [&a](const segment::Segment& s, bool kept) {
    a.segments.push_back(
        {{s.id, s.pair, toSeconds(s.start), toSeconds(s.end), s.peakEnergy}, kept, s.truncated});
  };
  seg.setListener({.opened = {},
                   .kept = [&](const segment::Segment& s) { add(s, true); },
                   .discarded = [&](const segment::Segment& s) { add(s, false); }});
  std::array<std::vector<double>, segment::kJointPairCount> streams;
  std::array<std::vector<double>, kAnalyzerJointCount> angle, jointEnergy;
  for (auto& v : streams) v.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const body::BodyFrame& f = frames[i];
    const segment::EnergySample& e = seg.push(f);
    const segment::EnergySample& k = ke ? ke->push(f) : e;
    for (std::size_t p = 0; p < segment::kJointPairCount; ++p) streams[p].push_back(e.filtered[p]);
    for (std::size_t j = 0; j < kAnalyzerJointCount; ++j) {
      const JointPair pair = jointPair(j);
      const Side side = jointSide(j);
      const bool stale = (f.stale & body::maskOf(segment::pairPart(pair, side))) != 0;
      angle[j].push_back(stale ? kNaN : segment::pairAngleDeg(f, pair, side));
      jointEnergy[j].push_back(
          stale ? kNaN
                : k.channelRaw[static_cast<std::size_t>(pair)][static_cast<std::size_t>(side)]);
    }
  }
  seg.flush(frames.back().updatedAt);
  std::sort(a.segments.begin(), a.segments.end(),
            [](const auto& x, const auto& y) { return x.id < y.id; });

  Buckets b;
  b.size = (n + points - 1) / points;
  b.count = (n + b.size - 1) / b.size;
  std::vector<double> t(n);
  for (std::size_t i = 0; i < n; ++i) t[i] = secondsOf(frames[i]);
  a.t = byFirst(t, b);
  for (std::size_t p = 0; p < kAnalyzerPartCount; ++p) {
    const PartInfo& info = kParts[p];
    const double m = info.massIndex >= 0 ? config.mass[static_cast<std::size_t>(info.massIndex)]
                                         : info.massOfOwn;
    const std::vector<double> v = partSpeeds(frames, info, config.velocitySpan);
    std::vector<double> energy(n);
    for (std::size_t i = 0; i < n; ++i) {
      const double u = v[i] / config.velocityUnitCmPerS;
      energy[i] = 0.5 * m * u * u;
    }
    a.speed[p] = byMax(v, b);
    a.partEnergy[p] = byMax(energy, b);
  }
  for (std::size_t j = 0; j < kAnalyzerJointCount; ++j) {
    a.angle[j] = byFirst(angle[j], b);
    a.jointEnergy[j] = byMax(jointEnergy[j], b);
  }
  for (std::size_t p = 0; p < segment::kJointPairCount; ++p) a.streams[p] = byMax(streams[p], b);
  *out = std::move(a);
  return Status::ok();
}

std::string settingsJson(const segment::SegmenterConfig& config) {
  return settingsObject(config).dump();
}

namespace {

Json analysisObject(const Analysis& a) {
  Json j = Json::object();
  j["settings"] = settingsObject(a.config);
  j["region"] = {a.fromS, a.toS};
  j["frames"] = a.frames;
  j["threshold"] = a.config.thresholdValue();
  Json t = Json::array();
  for (double x : a.t) t.push_back(rounded(x, 1e6));
  j["t"] = std::move(t);
  Json parts = Json::object();
  for (std::size_t p = 0; p < kAnalyzerPartCount; ++p)
    parts[std::string(analyzerPartName(p))] = {{"speed", series(a.speed[p])},
                                               {"energy", series(a.partEnergy[p])}};
  j["parts"] = std::move(parts);
  Json joints = Json::object();
  for (std::size_t k = 0; k < kAnalyzerJointCount; ++k)
    joints[std::string(analyzerJointName(k))] = {{"angle", series(a.angle[k])},
                                                 {"energy", series(a.jointEnergy[k])}};
  j["joints"] = std::move(joints);
  Json streams = Json::object();
  for (std::size_t p = 0; p < segment::kJointPairCount; ++p)
    streams[std::string(segment::jointPairName(static_cast<JointPair>(p)))] = series(a.streams[p]);
  j["streams"] = std::move(streams);
  Json segments = Json::array();
  for (const auto& s : a.segments)
    segments.push_back({{"id", s.id},
                        {"pair", std::string(segment::jointPairName(s.pair))},
                        {"start", rounded(s.startS, 1e6)},
                        {"end", rounded(s.endS, 1e6)},
                        {"length", rounded(s.endS - s.startS, 1e6)},
                        {"peak", rounded(s.peak)},
                        {"kept", s.kept},
                        {"truncated", s.truncated}});
  j["segments"] = std::move(segments);
  j["kept"] = a.keptCount();
  j["discarded"] = a.segments.size() - a.keptCount();
  return j;
}

Json helloObject(const LoadedRecording& r, const segment::SegmenterConfig& settings,
                 const fs::path& segmenterFile) {
  Json j = Json::object();
  j["type"] = "hello";
  j["v"] = kAnalyzerVersion;
  j["protocol"] = std::string(kAnalyzerProtocol);
  j["version"] = kAnalyzerVersion;
  j["file"] = r.file;
  j["duration"] = r.durationS();
  j["frameCount"] = r.frames.size();
  j["rateHz"] = r.periodS() > 0.0 ? 1.0 / r.periodS() : 0.0;
  if (r.problem) j["problem"] = *r.problem;
  Json parts = Json::array(), joints = Json::array(), pairs = Json::array(), models = Json::array();
  for (std::size_t p = 0; p < kAnalyzerPartCount; ++p) parts.push_back(analyzerPartName(p));
  for (std::size_t k = 0; k < kAnalyzerJointCount; ++k) joints.push_back(analyzerJointName(k));
  for (std::size_t p = 0; p < segment::kJointPairCount; ++p)
    pairs.push_back(segment::jointPairName(static_cast<JointPair>(p)));
  Json defaults = Json::object();
  for (auto m : {segment::AttentionModel::KineticEnergy, segment::AttentionModel::Momentum,
                 segment::AttentionModel::Power, segment::AttentionModel::PositionKineticEnergy}) {
    models.push_back(segment::attentionModelName(m));
    defaults[std::string(segment::attentionModelName(m))] = segment::defaultThreshold(m);
  }
  j["parts"] = std::move(parts);
  j["joints"] = std::move(joints);
  j["pairs"] = std::move(pairs);
  j["models"] = std::move(models);
  j["defaultThresholds"] = std::move(defaults);
  j["settings"] = settingsObject(settings);
  j["segmenterFile"] = segmenterFile.string();
  return j;
}

}  // namespace

std::string analysisJson(const Analysis& analysis) { return analysisObject(analysis).dump(); }

AnalyzerSession::AnalyzerSession(LoadedRecording recording, AnalyzerOptions options)
    : recording_(std::move(recording)), options_(std::move(options)) {}

std::string AnalyzerSession::hello() const {
  return helloObject(recording_, options_.settings, options_.segmenterFile).dump();
}

std::string AnalyzerSession::handle(std::string_view text) {
  ++requests_;
  const Json request = Json::parse(text, nullptr, false);
  const auto refuse = [&](std::string_view type, std::string reason) {
    ++refused_;
    return reply(request, type, {Errc::InvalidArgument, std::move(reason)}).dump();
  };
  if (request.is_discarded() || !request.is_object())
    return refuse("", "not a JSON object (docs/analyzer.md § Protocol)");
  if (!request.contains("type") || !request["type"].is_string())
    return refuse("", "type: expected one of analyze, save, load");
  const std::string type = request["type"].get<std::string>();
  if (request.contains("id") && !request["id"].is_number_integer())
    return refuse(type, "id: expected an integer");

  // The file a save or load names (default: the one on the command line).
  const auto pathOf = [&](fs::path* out) -> Status {
    if (request.contains("path")) {
      if (!request["path"].is_string() || request["path"].get<std::string>().empty())
        return {Errc::InvalidArgument, "path: expected a file name"};
      *out = request["path"].get<std::string>();
    } else {
      *out = options_.segmenterFile;
    }
    if (out->empty()) return {Errc::InvalidArgument, "path: no segmenter file named"};
    return Status::ok();
  };

  if (type == "analyze") {
    segment::SegmenterConfig c;
    if (!request.contains("settings")) return refuse(type, "settings: missing");
    if (Status s = settingsFrom(request["settings"], &c); !s) return refuse(type, s.reason());
    double from = 0.0, to = recording_.durationS();
    if (request.contains("region")) {
      const Json& r = request["region"];
      if (!r.is_array() || r.size() != 2 || !r[0].is_number() || !r[1].is_number())
        return refuse(type, "region: expected [FROM, TO] seconds");
      from = r[0].get<double>();
      to = r[1].get<double>();
    }
    std::size_t points = 1500;
    if (request.contains("points")) {
      if (!request["points"].is_number_unsigned())
        return refuse(type, "points: expected a positive integer");
      points = request["points"].get<std::size_t>();
    }
    Analysis a;
    if (Status s = analyze(recording_, c, from, to, points, &a); !s)
      return refuse(type, s.reason());
    Json r = reply(request, type, Status::ok());
    r["analysis"] = analysisObject(a);
    return r.dump();
  }
  if (type == "save") {
    segment::SegmenterConfig c;
    fs::path path;
    if (!request.contains("settings")) return refuse(type, "settings: missing");
    if (Status s = settingsFrom(request["settings"], &c); !s) return refuse(type, s.reason());
    if (Status s = pathOf(&path); !s) return refuse(type, s.reason());
    const std::string file = segment::formatSegmenterFile(c);
    if (Status s = io::writeTextFileAtomic(path, file); !s) return refuse(type, s.reason());
    Json r = reply(request, type, Status::ok());
    r["path"] = path.string();
    r["text"] = file;
    return r.dump();
  }
  if (type == "load") {
    segment::SegmenterConfig c;
    std::string shown;
    std::string file;
    if (request.contains("text")) {
      if (!request["text"].is_string()) return refuse(type, "text: expected the file's text");
      file = request["text"].get<std::string>();
      shown = request.contains("name") && request["name"].is_string()
                  ? request["name"].get<std::string>()
                  : std::string("(uploaded)");
    } else {
      fs::path path;
      if (Status s = pathOf(&path); !s) return refuse(type, s.reason());
      Status status;
      file = io::readTextFile(path, status);
      if (!status) return refuse(type, status.reason());
      shown = path.string();
    }
    if (Status s = segment::parseSegmenterFile(file, shown, &c); !s) return refuse(type, s.reason());
    Json r = reply(request, type, Status::ok());
    r["path"] = shown;
    r["settings"] = settingsObject(c);
    return r.dump();
  }
  return refuse(type, "type: unknown '" + type + "'; expected analyze, save or load");
}

AnalyzerServer::AnalyzerServer(io::RealtimeRunner& runner, WebServerConfig web,
                               AnalyzerSession& session)
    : web_(runner, std::move(web)), session_(session) {
  web_.setOpenHandler(
      [this](ConnectionId id) { web_.send(id, makeMessage(session_.hello())); });
  web_.setMessageHandler([this](ConnectionId id, std::string_view text) {
    web_.send(id, makeMessage(session_.handle(text)));
  });
}

Status writeAnalyzerReport(const fs::path& dir, const fs::path& webRoot,
                           const LoadedRecording& recording, const Analysis& analysis) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return {Errc::IoError, "cannot create " + dir.string() + ": " + ec.message()};
  // The page's files, from the same web root the server serves.
  const std::array<std::pair<const char*, const char*>, 6> copies{{
      {"analyzer-report.html", "index.html"},
      {"analyzer.css", "analyzer.css"},
      {"analyzer-plots.js", "analyzer-plots.js"},
      {"analyzer-report.js", "analyzer-report.js"},
      {"lib/uPlot.iife.min.js", "uPlot.iife.min.js"},
      {"lib/uPlot.min.css", "uPlot.min.css"},
  }};
  for (const auto& [from, to] : copies) {
    Status status;
    const std::string text = io::readTextFile(webRoot / from, status);
    if (!status) return {Errc::IoError, "the report's page: " + status.reason()};
    if (Status s = io::writeTextFileAtomic(dir / to, text); !s) return s;
  }
  Json data = Json::object();
  data["hello"] = helloObject(recording, analysis.config, {});
  data["analysis"] = analysisObject(analysis);
  data["segmenterFile"] = segment::formatSegmenterFile(analysis.config);
  // "</" would end a script element in a page that inlined it; escape it
  // in any case so the file stays a plain script.
  std::string js = data.dump();
  for (std::size_t i = js.find("</"); i != std::string::npos; i = js.find("</", i + 2))
    js.replace(i, 2, "<\\/");
  if (Status s = io::writeTextFileAtomic(dir / "analysis.js",
                                         "window.DIRECTOR_ANALYSIS = " + js + ";\n");
      !s)
    return s;
  return io::writeTextFileAtomic(dir / "settings.segmenter.yaml",
                                 segment::formatSegmenterFile(analysis.config));
}

}  // namespace director::viewer

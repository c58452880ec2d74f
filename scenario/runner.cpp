// SPDX-License-Identifier: MIT
#include "scenario/runner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <map>
#include <memory>
#include <sys/resource.h>

#include "core/bms/client_session.hpp"
#include "core/bms/session.hpp"
#include "core/body/kinematics.hpp"
#include "core/director/controller.hpp"
#include "core/motion/scripted_subject.hpp"
#include "core/scheduler.hpp"
#include "drivers/flock_of_birds/protocol.hpp"
#include "emulators/cyberglove/fault_plan.hpp"
#include "io/runner.hpp"
#include "rig/live/live_rig.hpp"
#include "rig/sim_rig.hpp"
#include "scenario/assertions.hpp"
#include "server/bms_client.hpp"

namespace director::scenario {
namespace {

using rig::DeviceId;

double seconds(Instant t, Instant origin) { return toSeconds(t - origin); }
double ms(Duration d) { return toSeconds(d) * 1000.0; }

double cpuSeconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec) / 1e6;
}

std::string utcNow() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

// The parts a device's samples feed (for end-to-end latency per device).
body::PartMask partsOf(DeviceId id) {
  switch (id) {
    case DeviceId::Flock: return body::kMaskLA | body::kMaskRA | body::kMaskHED | body::kMaskTOR;
    case DeviceId::LeftGlove: return body::kMaskLH;
    case DeviceId::RightGlove: return body::kMaskRH;
    case DeviceId::Eye: return body::kMaskEYE;
  }
  return 0;
}

// The devices a part's values come from (rig/device_layer.cpp kPartSources).
std::vector<DeviceId> devicesOfPart(body::Part p) {
  switch (p) {
    case body::Part::LeftArm:
    case body::Part::LeftHand: return {DeviceId::Flock, DeviceId::LeftGlove};
    case body::Part::RightArm:
    case body::Part::RightHand: return {DeviceId::Flock, DeviceId::RightGlove};
    case body::Part::Eye: return {DeviceId::Flock, DeviceId::Eye};
    case body::Part::Head:
    case body::Part::Torso: return {DeviceId::Flock};
  }
  return {};
}

// The part whose samples a DOF is computed from (Dof order, skeleton.hpp).
body::Part partOfDof(std::size_t dof) {
  const std::size_t side = dof < body::kSideStride ? 0 : 1;
  const std::size_t local = dof % body::kSideStride;
  if (dof >= 2 * body::kSideStride) return dof >= 47 ? body::Part::Eye : body::Part::Head;
  if (local < 7) return side == 0 ? body::Part::LeftArm : body::Part::RightArm;
  return side == 0 ? body::Part::LeftHand : body::Part::RightHand;
}

// The DOFs compared with the script and plotted: arms, a finger each side, the neck.
const std::vector<body::Dof>& comparedDofs() {
  static const std::vector<body::Dof> dofs{
      body::Dof::LeftShoulderElevation, body::Dof::LeftElbowFlex,   body::Dof::LeftWristPitch,
      body::Dof::LeftForeMcp,           body::Dof::RightShoulderElevation,
      body::Dof::RightElbowFlex,        body::Dof::RightWristPitch, body::Dof::RightForeMcp,
      body::Dof::NeckElevation};
  return dofs;
}

double angleDiff(double a, double b) {
  double d = std::fmod(a - b, 360.0);
  if (d > 180.0) d -= 360.0;
  if (d < -180.0) d += 360.0;
  return std::abs(d);
}

// What one device's link looks like to the line budget.
struct DeviceSetup {
  DeviceId id;
  std::string name;
  std::string kind;
  std::string link;
  double nominalHz = 0;  ///< per bird for the flock
  int units = 1;         ///< birds on this link
  double baud = 0;
  double specRecordBytes = 0;  ///< from the spec (flock); 0 = measured
};

std::vector<DeviceSetup> setupOf(const rig::RigFile& rig) {
  std::vector<DeviceSetup> out;
  if (rig.flock) {
    const auto& f = *rig.flock;
    DeviceSetup d{DeviceId::Flock, "flock", "flock", f.links.size() == 1 ? "flock" : "flock (per-bird ports)",
                  f.measurementRateHz / std::max(1, f.reportRate), f.birds, double(f.baud), 0};
    fob::RecordShape shape;
    shape.format = f.format;
    shape.groupAddress = f.links.size() == 1 && f.birds > 1;
    d.specRecordBytes = static_cast<double>(shape.length());
    if (f.links.size() > 1) d.units = 1;  // one bird per port: the budget is per port
    out.push_back(d);
  }
  for (const auto& g : rig.gloves) {
    const DeviceId id = rig::gloveDevice(g.side);
    const std::string name(rig::deviceName(id));
    out.push_back({id, name, "glove", name, g.rateHz, 1, double(g.baud), 0});
  }
  if (rig.eye) out.push_back({DeviceId::Eye, "eye", "eye", "eye", rig.eye->rateHz, 1,
                              double(rig.eye->effectiveBaud()), 0});
  return out;
}

// Collects every figure from the device layer, the frames and the client.
class Observer {
 public:
  Observer(const LoadedScenario& l, RunResult& result, rig::DeviceLayer& layer,
           const motion::ScriptedSubject* subject)
      : l_(l), r_(result), layer_(layer), subject_(subject), setup_(setupOf(l.rig)) {
    for (const auto& s : setup_) {
      DeviceFigures d;
      d.name = s.name;
      d.kind = s.kind;
      d.link = s.link;
      d.nominalHz = s.nominalHz;
      d.baud = s.baud;
      r_.devices.push_back(d);
      perDevice_.emplace_back();
    }
    layer_.onSample([this](const rig::SampleEvent& e) { onSample(e); });
    frameSub_ = layer_.frames().subscribe([this](const body::BodyFrame& f) { onFrame(f); });
    segmenter_ = std::make_unique<segment::Segmenter>(segment::SegmenterConfig{});
    r_.energyThreshold = segmenter_->config().thresholdValue();
    for (std::size_t p = 0; p < segment::kJointPairCount; ++p)
      r_.energy.push_back({std::string(segment::jointPairName(static_cast<segment::JointPair>(p))), {}});
    segment::SegmenterListener listener;
    listener.discarded = [this](const segment::Segment& s) {
      r_.segments.push_back({s.id, std::string(segment::jointPairName(s.pair)),
                             seconds(s.start, origin_), seconds(s.end, origin_), s.peakEnergy, false});
    };
    segmenter_->setListener(listener);
    for (auto dof : comparedDofs()) {
      AngleFigures a;
      a.dof = std::string(body::dofName(dof));
      a.scripted.name = "scripted";
      a.recovered.name = "recovered";
      r_.angles.push_back(a);
      sq_.push_back(0.0);
      n_.push_back(0);
    }
  }

  // Scenario time 0: figures count from here.
  void begin(Instant origin) {
    origin_ = origin;
    begun_ = true;
  }

  void onSample(const rig::SampleEvent& e) {
    if (!begun_) return;
    const std::size_t i = indexOf(e.device);
    if (i >= perDevice_.size()) return;
    auto& pd = perDevice_[i];
    const auto& t = e.timing;
    ++pd.samples;
    const double at = seconds(t.decoded, origin_);
    const auto window = static_cast<std::size_t>(std::max(0.0, at));
    if (pd.perSecond.size() <= window) pd.perSecond.resize(window + 1, 0);
    ++pd.perSecond[window];
    if (auto it = pd.lastDecoded.find(e.unit); it != pd.lastDecoded.end())
      r_.devices[i].interArrivalMs.push_back(ms(t.decoded - it->second));
    pd.lastDecoded[e.unit] = t.decoded;
    pd.wire.push_back(ms(t.lastByte - t.firstByte));
    pd.decode.push_back(ms(t.decoded - t.lastByte));
    if (t.measured) pd.deviceToDecoded.push_back(ms(t.decoded - *t.measured));
    pd.firstBytes.push_back(t.firstByte);
    pd.lastSampleAt = t.measured.value_or(t.firstByte);
    pd.decodedAt.push_back(t.decoded);
  }

  void onFrame(const body::BodyFrame& f) {
    if (!begun_) return;
    ++published_;
    if (!firstPublished_) firstPublished_ = f.sequence;
    const body::PartMask stale = effectiveStale(f);
    const auto oldest = oldestSamples(f);
    for (std::size_t i = 0; i < setup_.size(); ++i) {
      if (stale & partsOf(setup_[i].id)) ++r_.devices[i].staleFrames;
    }
    for (std::size_t p = 0; p < body::kPartCount; ++p)
      if (oldest[p] && !(stale & body::maskOf(static_cast<body::Part>(p))))
        model_.push_back(ms(f.updatedAt - *oldest[p]));
    oldest_[f.sequence] = {oldest, stale};
    while (oldest_.size() > 512) oldest_.erase(oldest_.begin());
    if (subject_) compareAngles(f, stale, oldest);
  }

  // The oldest sample instant per part; where the model left it unset (a
  // part whose other device is not in the rig), the oldest of the newest
  // samples of the part's devices that are present.
  std::array<std::optional<Instant>, body::kPartCount> oldestSamples(const body::BodyFrame& f) const {
    auto out = f.oldestSampleAt;
    for (std::size_t p = 0; p < body::kPartCount; ++p) {
      if (out[p]) continue;
      for (DeviceId id : devicesOfPart(static_cast<body::Part>(p))) {
        const std::size_t i = indexOf(id);
        if (i >= setup_.size() || !perDevice_[i].lastSampleAt) continue;
        if (!out[p] || *perDevice_[i].lastSampleAt < *out[p]) out[p] = perDevice_[i].lastSampleAt;
      }
    }
    return out;
  }

  // The frame's stale parts, except those stale only because a device they
  // also draw on is not in the rig (a flock alone still moves the arms):
  // such a part counts as fresh while every device of it that is present is.
  body::PartMask effectiveStale(const body::BodyFrame& f) const {
    body::PartMask stale = f.stale;
    for (std::size_t p = 0; p < body::kPartCount; ++p) {
      const auto part = static_cast<body::Part>(p);
      if (!(stale & body::maskOf(part))) continue;
      bool absent = false, presentFresh = true, anyPresent = false;
      for (DeviceId id : devicesOfPart(part)) {
        if (indexOf(id) >= setup_.size()) {
          absent = true;
          continue;
        }
        anyPresent = true;
        presentFresh = presentFresh && !layer_.status(id).stale;
      }
      if (absent && anyPresent && presentFresh) stale &= ~body::maskOf(part);
    }
    return stale;
  }

  // A client sample (virtual or TCP): latency to the client, the controller.
  void onClientSample(const bms::BodySample& s, control::MasterController& mc) {
    if (!begun_) return;
    const auto& rec = s.record;
    if (!firstClient_) firstClient_ = rec.frameSequence;
    lastClient_ = rec.frameSequence;
    ++clientRecords_;
    clientLatency_.push_back(ms(s.receivedAt - rec.modelUpdatedAt));
    if (auto it = oldest_.find(rec.frameSequence); it != oldest_.end()) {
      const auto& [oldest, stale] = it->second;
      for (std::size_t p = 0; p < body::kPartCount; ++p) {
        if (!oldest[p] || (stale & body::maskOf(static_cast<body::Part>(p)))) continue;
        const double e2e = ms(s.receivedAt - *oldest[p]);
        endToEnd_.push_back(e2e);
        for (std::size_t i = 0; i < setup_.size(); ++i)
          if (partsOf(setup_[i].id) & body::maskOf(static_cast<body::Part>(p)))
            perDevice_[i].endToEnd.push_back(e2e);
      }
    }
    const body::BodyFrame frame = s.frame();
    const auto& e = segmenter_->push(frame);
    if (frame.sequence % 5 == 0)
      for (std::size_t p = 0; p < segment::kJointPairCount; ++p)
        r_.energy[p].points.push_back({seconds(e.at, origin_), e.filtered[p]});
    mc.onBodyFrame(frame);
  }

  void fault(const FaultSpec& spec, Instant at, const std::string& device) {
    FaultRecord f;
    f.at = spec.atSeconds;
    f.target = spec.link.empty() ? spec.device : spec.link;
    f.kind = spec.kind;
    f.label = spec.label;
    f.device = device;
    r_.faults.push_back(f);
    const bool lasting = spec.kind == "silence" || spec.kind == "unplug" || spec.kind == "stall" ||
                         spec.kind == "blink";
    faultEnds_.push_back(at + (lasting ? fromSeconds(spec.forSeconds) : Duration{}));
  }

  void finish(Instant end) {
    segmenter_->flush(end);
    const double span = seconds(end, origin_);
    for (std::size_t i = 0; i < setup_.size(); ++i) {
      auto& d = r_.devices[i];
      auto& pd = perDevice_[i];
      const double units = setup_[i].id == DeviceId::Flock ? l_.rig.flock->birds : 1.0;
      d.received = pd.samples;
      d.deliveredHz = span > 0 ? static_cast<double>(pd.samples) / units / span : 0.0;
      for (std::size_t w = 0; w < pd.perSecond.size() && static_cast<double>(w) + 1.0 <= span + 1e-9; ++w)
        d.rateSeries.push_back({static_cast<double>(w) + 0.5, pd.perSecond[w] / units});
      const auto st = layer_.status(setup_[i].id);
      d.lost = st.lost - lostAtStart_[i];
      d.resyncs = st.resyncs - resyncsAtStart_[i];
      d.resets = st.resets - resetsAtStart_[i];
      // Record bytes from the wire time of a record (10 bits a byte at the baud).
      const double wireMs = percentile(pd.wire, 50.0);
      d.recordBytes = setup_[i].specRecordBytes > 0
                          ? setup_[i].specRecordBytes
                          : (pd.wire.empty() ? 0.0 : std::round(wireMs * d.baud / 10000.0) + 1.0);
      d.wireMsPerRecord = d.recordBytes * 10.0 / d.baud * 1000.0;
      d.clientReceived = clientRecords_;
      stage(d.name, "wire", pd.wire);
      stage(d.name, "decode", pd.decode);
      if (!pd.deviceToDecoded.empty()) stage(d.name, "device-to-decoded", pd.deviceToDecoded);
      stage(d.name, "end-to-end", pd.endToEnd);
      stage(d.name, "interval", d.interArrivalMs);
      // Line budget per link.
      RunResult::LinkBudget b;
      b.link = setup_[i].link;
      b.baud = d.baud;
      b.capacityBytesPerSecond = d.baud / 10.0;
      b.neededBytesPerSecond = d.recordBytes * d.nominalHz * setup_[i].units;
      b.exceeded = b.neededBytesPerSecond > b.capacityBytesPerSecond;
      r_.budgets.push_back(b);
    }
    std::vector<double> wire, decode;
    for (const auto& pd : perDevice_) {
      wire.insert(wire.end(), pd.wire.begin(), pd.wire.end());
      decode.insert(decode.end(), pd.decode.begin(), pd.decode.end());
    }
    stage("all", "wire", wire);
    stage("all", "decode", decode);
    stage("all", "model", model_);
    stage("all", "client", clientLatency_);
    stage("all", "end-to-end", endToEnd_);
    // Recovery: from the end of each fault to the first sample of its
    // device whose first byte came after it.
    for (std::size_t k = 0; k < r_.faults.size(); ++k) {
      const std::size_t i = indexOfName(r_.faults[k].device);
      if (i >= perDevice_.size()) continue;
      const auto& pd = perDevice_[i];
      for (std::size_t s = 0; s < pd.firstBytes.size(); ++s)
        if (pd.firstBytes[s] >= faultEnds_[k]) {
          r_.faults[k].recoverySeconds = toSeconds(pd.decodedAt[s] - faultEnds_[k]);
          break;
        }
    }
    // Client accounting: every frame published from the first one the
    // client saw (the last may still be on its way).
    r_.clientFrames = clientRecords_;
    r_.bodyFrames = firstClient_ && firstPublished_
                        ? published_ - (*firstClient_ - *firstPublished_)
                        : published_;
    for (std::size_t a = 0; a < r_.angles.size(); ++a)
      r_.angles[a].rmsErrorDeg = n_[a] ? std::sqrt(sq_[a] / static_cast<double>(n_[a])) : 0.0;
  }

  // Counters at scenario time 0, so figures cover the scenario only.
  void snapshotCounters() {
    for (const auto& s : setup_) {
      const auto st = layer_.status(s.id);
      lostAtStart_.push_back(st.lost);
      resyncsAtStart_.push_back(st.resyncs);
      resetsAtStart_.push_back(st.resets);
    }
  }

  void setEmitted(std::size_t i, std::uint64_t n) { r_.devices[i].emitted = n; }
  [[nodiscard]] const std::vector<DeviceSetup>& setup() const { return setup_; }
  [[nodiscard]] std::size_t indexOfName(const std::string& name) const {
    for (std::size_t i = 0; i < setup_.size(); ++i)
      if (setup_[i].name == name) return i;
    return setup_.size();
  }

  // Partial figures for the progress line.
  void progress(RunResult& partial, Instant now) const {
    partial.devices = r_.devices;
    const double span = std::max(1e-9, seconds(now, origin_));
    for (std::size_t i = 0; i < setup_.size(); ++i) {
      const double units = setup_[i].id == DeviceId::Flock ? l_.rig.flock->birds : 1.0;
      partial.devices[i].deliveredHz = static_cast<double>(perDevice_[i].samples) / units / span;
    }
  }

 private:
  struct PerDevice {
    std::uint64_t samples = 0;
    std::vector<std::uint32_t> perSecond;
    std::map<int, Instant> lastDecoded;
    std::vector<double> wire, decode, deviceToDecoded, endToEnd;
    std::vector<Instant> firstBytes, decodedAt;
    std::optional<Instant> lastSampleAt;  ///< measured (or first byte) of the newest sample
  };

  std::size_t indexOf(DeviceId id) const {
    for (std::size_t i = 0; i < setup_.size(); ++i)
      if (setup_[i].id == id) return i;
    return setup_.size();
  }

  void stage(const std::string& device, const std::string& name, const std::vector<double>& samples) {
    StageFigures s;
    s.device = device;
    s.stage = name;
    s.samplesMs = samples;
    s.ms = distributionOf(samples);
    r_.latency.push_back(std::move(s));
  }

  void compareAngles(const body::BodyFrame& f, body::PartMask stale,
                     const std::array<std::optional<Instant>, body::kPartCount>& oldest) {
    const bool plot = f.sequence % 5 == 0;
    for (std::size_t a = 0; a < comparedDofs().size(); ++a) {
      const auto dof = static_cast<std::size_t>(comparedDofs()[a]);
      const auto part = static_cast<std::size_t>(partOfDof(dof));
      if (stale & body::maskOf(static_cast<body::Part>(part))) continue;
      // The truth at the instant the part's oldest sample was taken.
      const Instant at = oldest[part].value_or(f.updatedAt);
      const double truth = body::canonicalPosture(subject_->postureAt(at)).angleDeg[dof];
      const double got = f.angleDeg[dof];
      // Skip the first half second: the filters are filling.
      if (seconds(f.updatedAt, origin_) >= 0.5) {
        const double err = angleDiff(got, truth);
        r_.angles[a].maxErrorDeg = std::max(r_.angles[a].maxErrorDeg, err);
        sq_[a] += err * err;
        ++n_[a];
      }
      if (plot) {
        r_.angles[a].scripted.points.push_back({seconds(at, origin_), truth});
        r_.angles[a].recovered.points.push_back({seconds(f.updatedAt, origin_), got});
      }
    }
  }

  const LoadedScenario& l_;
  RunResult& r_;
  rig::DeviceLayer& layer_;
  const motion::ScriptedSubject* subject_;
  std::vector<DeviceSetup> setup_;
  std::vector<PerDevice> perDevice_;
  bms::Subscription frameSub_;
  std::unique_ptr<segment::Segmenter> segmenter_;
  Instant origin_{};
  bool begun_ = false;
  std::uint64_t published_ = 0;
  std::optional<std::uint64_t> firstPublished_;
  std::optional<std::uint64_t> firstClient_;
  std::uint64_t lastClient_ = 0;
  std::uint64_t clientRecords_ = 0;
  std::vector<double> model_, clientLatency_, endToEnd_;
  struct FrameTimes {
    std::array<std::optional<Instant>, body::kPartCount> oldest;
    body::PartMask stale = 0;
  };
  std::map<std::uint64_t, FrameTimes> oldest_;
  std::vector<Instant> faultEnds_;
  std::vector<double> sq_;
  std::vector<std::uint64_t> n_;
  std::vector<std::uint64_t> lostAtStart_, resyncsAtStart_, resetsAtStart_;
};

// The controller, bee and words, as `director direct` wires them.
struct Director {
  Director(Executor& executor, const LoadedScenario& l, Instant origin, RunResult& r)
      : link(bee), mc(executor, link, config(l)) {
    animator.add(bee);
    mc.attach(animator);
    mc.setDecisionSink([&r, origin](const control::Decision& d) {
      DecisionRecord rec;
      rec.at = seconds(d.at, origin);
      rec.kind = std::string(control::decisionKindName(d.kind));
      rec.rule = d.rule;
      rec.sent = d.sent;
      rec.json = control::decisionToJson(d);
      for (const auto& line : d.sent) {
        char t[32];
        std::snprintf(t, sizeof t, "%.2f", rec.at);
        r.beeCommands.push_back(std::string(t) + " " + line);
      }
      r.decisions.push_back(std::move(rec));
    });
    mc.setSegmentSink([&r, origin](const segment::Segment& s) {
      r.segments.push_back({s.id, std::string(segment::jointPairName(s.pair)),
                            seconds(s.start, origin), seconds(s.end, origin), s.peakEnergy, true});
    });
    std::vector<control::Utterance> words = l.scenario.utterances;
    for (auto& u : words) {
      u.start = origin + (u.start - kTimeZero);
      u.end = origin + (u.end - kTimeZero);
      for (auto& w : u.words) {
        w.start = origin + (w.start - kTimeZero);
        w.end = origin + (w.end - kTimeZero);
      }
      r.utterances.push_back({seconds(u.start, origin), seconds(u.end, origin), u.text()});
    }
    if (l.scenario.heard.empty()) {
      speech = std::make_unique<control::TranscriptPlayer>(
          executor, std::move(words), fromSeconds(l.scenario.recognitionLatencySeconds));
    } else {
      // Recognised audio: the same words, each at the instant it was heard.
      std::vector<control::TimedUtterance> heard;
      for (std::size_t i = 0; i < words.size(); ++i)
        heard.push_back({words[i], origin + (l.scenario.heard[i].deliverAt - kTimeZero)});
      speech = std::make_unique<control::TranscriptPlayer>(executor, std::move(heard));
    }
    mc.listen(*speech);
    speech->start();
    animator.start(executor, executor.now());
  }
  ~Director() { animator.stop(); }
  static control::ControllerConfig config(const LoadedScenario& l) {
    control::ControllerConfig c;
    c.startInBeeMode = l.scenario.beeMode;
    return c;
  }
  creatures::Bee bee;
  control::InProcessBee link;
  creatures::Animator animator;
  control::MasterController mc;
  std::unique_ptr<control::TranscriptPlayer> speech;
};

// The device a fault's target names ("flock", "flock-2", "glove-left", "eye").
std::string deviceOfTarget(const std::string& target) {
  if (target.rfind("flock", 0) == 0) return "flock";
  return target;
}

Status applyDeviceFault(rig::EmulatedRig& emu, Executor& executor, const FaultSpec& f) {
  const std::string where = "fault at line " + std::to_string(f.line) + ": ";
  if (f.device == "flock") {
    auto* flock = emu.flock();
    if (!flock) return {Errc::InvalidArgument, where + "the rig has no emulated flock"};
    using K = fob::emu::DeviceFaultKind;
    fob::emu::DeviceFault d;
    d.address = f.bird;
    d.count = f.count;
    d.duration = fromSeconds(f.forSeconds);
    if (f.kind == "silence") d.kind = K::Silence;
    else if (f.kind == "garbage") d.kind = K::GarbageBurst;
    else if (f.kind == "lost-byte") d.kind = K::DropPhasingByte;
    else if (f.kind == "truncate") d.kind = K::TruncateRecord;
    else if (f.kind == "reset") d.kind = K::ResetMidStream;
    else if (f.kind == "flip") d.kind = K::FlipBits;
    else return {Errc::InvalidArgument, where + "the flock has no '" + f.kind + "' fault (silence, garbage, lost-byte, truncate, reset, flip)"};
    flock->injectFault(d);
    return Status::ok();
  }
  if (f.device == "glove-left" || f.device == "glove-right") {
    auto* g = emu.glove(f.device == "glove-left" ? body::Side::Left : body::Side::Right);
    if (!g) return {Errc::InvalidArgument, where + "the rig has no emulated " + f.device};
    using K = glove::DeviceFault::Kind;
    glove::DeviceFault d;
    d.count = f.count;
    d.duration = fromSeconds(f.forSeconds);
    if (f.kind == "unplug") {
      d.kind = K::Unplug;
      glove::applyFault(*g, d);
      // Plugged back in after `for`.
      executor.scheduleAt(executor.now() + fromSeconds(f.forSeconds), [g] {
        glove::DeviceFault back;
        back.kind = glove::DeviceFault::Kind::Replug;
        glove::applyFault(*g, back);
      });
      return Status::ok();
    }
    if (f.kind == "garbage") d.kind = K::Garbage;
    else if (f.kind == "lost-byte") d.kind = K::LoseByte;
    else if (f.kind == "truncate") d.kind = K::Truncate;
    else if (f.kind == "silence") d.kind = K::Silence;
    else if (f.kind == "reset") d.kind = K::Reset;
    else return {Errc::InvalidArgument, where + "a glove has no '" + f.kind + "' fault (unplug, garbage, lost-byte, truncate, silence, reset)"};
    glove::applyFault(*g, d);
    return Status::ok();
  }
  if (f.device == "eye") {
    auto* e = emu.eye();
    if (!e) return {Errc::InvalidArgument, where + "the rig has no emulated eye tracker"};
    using K = eye::EyeFaultKind;
    eye::EyeDeviceFault d;
    d.duration = fromSeconds(f.forSeconds);
    d.count = f.count;
    if (f.kind == "blink") d.kind = K::LossOfTrack;
    else if (f.kind == "garbage") d.kind = K::Garbage;
    else if (f.kind == "lost-byte") d.kind = K::LostByte;
    else if (f.kind == "truncate") d.kind = K::TruncatedRecord;
    else if (f.kind == "silence") d.kind = K::Silence;
    else return {Errc::InvalidArgument, where + "the eye tracker has no '" + f.kind + "' fault (blink, garbage, lost-byte, truncate, silence)"};
    return e->inject(d);
  }
  return {Errc::InvalidArgument, where + "no device '" + f.device + "' (flock, glove-left, glove-right, eye)"};
}

link::SimWire* wireOf(rig::SimRig& sim, const std::string& target) {
  if (target == "flock") return sim.flockWire(0);
  if (target.rfind("flock-", 0) == 0) {
    const int n = std::atoi(target.c_str() + 6);
    return n >= 1 ? sim.flockWire(static_cast<std::size_t>(n - 1)) : nullptr;
  }
  if (target == "glove-left") return sim.gloveWire(body::Side::Left);
  if (target == "glove-right") return sim.gloveWire(body::Side::Right);
  if (target == "eye") return sim.eyeWire();
  return nullptr;
}

link::Fault lineFault(const FaultSpec& f, Instant at) {
  link::Fault lf;
  if (f.kind == "drop") lf.kind = link::FaultKind::DropBytes;
  else if (f.kind == "flip") lf.kind = link::FaultKind::FlipBits;
  else if (f.kind == "garbage") lf.kind = link::FaultKind::InsertGarbage;
  else if (f.kind == "truncate") lf.kind = link::FaultKind::Truncate;
  else if (f.kind == "stall") lf.kind = link::FaultKind::Stall;
  else lf.kind = link::FaultKind::HangUp;
  lf.direction = f.direction;
  lf.atInstant = at;
  lf.count = std::max<std::uint32_t>(1, f.count);
  lf.stall = fromSeconds(f.forSeconds);
  lf.label = f.label;
  return lf;
}

void emitted(Observer& obs, rig::EmulatedRig& emu) {
  for (std::size_t i = 0; i < obs.setup().size(); ++i) {
    switch (obs.setup()[i].id) {
      case DeviceId::Flock: obs.setEmitted(i, emu.flockRecordsSent()); break;
      case DeviceId::LeftGlove: obs.setEmitted(i, emu.gloveRecordsSent(body::Side::Left)); break;
      case DeviceId::RightGlove: obs.setEmitted(i, emu.gloveRecordsSent(body::Side::Right)); break;
      case DeviceId::Eye: obs.setEmitted(i, emu.eyeRecordsSent()); break;
    }
  }
}

// Every device of the layer delivering, and a frame published.
bool streaming(rig::DeviceLayer& layer) {
  if (!layer.frames().latest()) return false;
  for (const auto& st : layer.status())
    if (st.stale) return false;
  return true;
}

void header(const LoadedScenario& l, const RunOptions& o, RunResult& r) {
  r.scenario = l.scenario.name;
  r.file = l.file.string();
  r.description = l.scenario.description;
  r.mode = o.mode == RunMode::Virtual ? "virtual" : o.mode == RunMode::Realtime ? "realtime" : "against-rig";
  r.rig = l.rig.name;
  r.seed = o.seed.value_or(l.scenario.seed);
  r.durationSeconds = l.scenario.durationSeconds;
  r.plannedChecks = l.scenario.checks.size();
  r.wall.startedAt = utcNow();
}

Status runVirtual(const LoadedScenario& l, const RunOptions& o, RunResult& r) {
  VirtualScheduler scheduler;
  motion::MotionScript script = l.motion;
  script.noise.seed = r.seed;
  motion::ScriptedSubject subject(l.rig.body, l.calibration, script, kTimeZero);
  subject.setNoise(l.scenario.noise);
  rig::SimRig sim(scheduler, l.rig, subject, l.calibration, r.seed);
  Observer obs(l, r, sim.layer(), &subject);
  if (const Status s = sim.start(); !s) return s;
  // Streaming: every device of the rig delivering (not SimRig::runUntilStreaming,
  // which also waits for a frame with no stale part: never, on a partial rig).
  const Instant limit = scheduler.now() + std::chrono::seconds(30);
  while (!streaming(sim.layer()) && scheduler.now() < limit)
    scheduler.runFor(std::chrono::milliseconds(10));
  if (!streaming(sim.layer()))
    r.notes.push_back("not every device was streaming after 30 s of virtual time");
  const Instant origin = scheduler.now();
  subject.setStart(origin);
  obs.snapshotCounters();
  const std::uint64_t emittedAtStart[4] = {sim.emulators().flockRecordsSent(),
                                           sim.emulators().gloveRecordsSent(body::Side::Left),
                                           sim.emulators().gloveRecordsSent(body::Side::Right),
                                           sim.emulators().eyeRecordsSent()};
  obs.begin(origin);

  // The BMS server and client sessions over an in-memory byte path.
  Director director(scheduler, l, origin, r);
  std::unique_ptr<bms::ServerSession> server;
  bms::ClientSession::Handlers handlers;
  handlers.sample = [&](const bms::BodySample& s) { obs.onClientSample(s, director.mc); };
  bms::SessionConfig want{body::kMaskAll, bms::toMilliHz(l.rig.modelUpdateHz), bms::Mode::Stream};
  bms::ClientSession client(want, handlers);
  bool wakePosted = false;
  server = std::make_unique<bms::ServerSession>(scheduler, sim.layer().frames(), bms::SessionLimits{}, 1, [&] {
    if (wakePosted) return;
    wakePosted = true;
    scheduler.post([&] {
      wakePosted = false;
      for (const auto& bytes : server->takeOutput(scheduler.now(), 64))
        client.onBytes(bytes, scheduler.now());
    });
  });
  server->onBytes(client.hello());

  // Faults, at their instants.
  Status faultStatus;
  for (const auto& f : l.scenario.faults) {
    const Instant at = origin + fromSeconds(f.atSeconds);
    const std::string device = deviceOfTarget(f.isLineFault() ? f.link : f.device);
    if (obs.indexOfName(device) >= obs.setup().size())
      return {Errc::InvalidArgument, l.file.string() + ": fault at line " + std::to_string(f.line) +
                                         ": no device '" + device + "' in the rig"};
    if (f.isLineFault()) {
      auto* wire = wireOf(sim, f.link);
      if (!wire)
        return {Errc::InvalidArgument, l.file.string() + ": fault at line " + std::to_string(f.line) +
                                           ": no link '" + f.link + "' (flock, flock-N, glove-left, glove-right, eye)"};
      wire->addFault(lineFault(f, at));
      obs.fault(f, at, device);
    } else {
      obs.fault(f, at, device);
      scheduler.scheduleAt(at, [&, f] {
        const Status s = applyDeviceFault(sim.emulators(), scheduler, f);
        if (!s && faultStatus) faultStatus = s;
      });
    }
  }

  const Instant end = origin + fromSeconds(l.scenario.durationSeconds);
  for (Instant t = origin; t < end;) {
    t = std::min(end, t + std::chrono::seconds(1));
    scheduler.runUntil(t);
    if (o.progress) {
      RunResult partial = r;
      obs.progress(partial, t);
      o.progress(partial, toSeconds(t - origin));
    }
  }
  if (!faultStatus) return {Errc::InvalidArgument, l.file.string() + ": " + faultStatus.reason()};
  obs.finish(end);
  emitted(obs, sim.emulators());
  for (std::size_t i = 0; i < r.devices.size(); ++i) {
    const auto k = static_cast<std::size_t>(obs.setup()[i].id);
    r.devices[i].emitted -= std::min(r.devices[i].emitted, emittedAtStart[k]);
  }
  sim.stop();
  return Status::ok();
}

Status runLive(const LoadedScenario& l, const RunOptions& o, RunResult& r) {
  io::RealtimeRunner runner;
  motion::MotionScript script = l.motion;
  script.noise.seed = r.seed;
  motion::ScriptedSubject subject(l.rig.body, l.calibration, script, kTimeZero);
  subject.setNoise(l.scenario.noise);
  rig::LiveRigOptions lo;
  lo.server.port = 0;
  lo.seed = r.seed;
  rig::LiveRig live(runner, l.rig, subject, l.calibration, lo);
  const bool scripted = o.mode != RunMode::AgainstRig;
  if (const Status s = live.start(); !s) return s;
  Observer obs(l, r, live.layer(), scripted ? &subject : nullptr);
  for (const auto& link : live.links())
    r.notes.push_back("link " + link.device + " " + link.path + (link.emulated ? " (emulated)" : ""));
  // Streaming: every device delivered and a frame without stale parts.
  if (!runner.runUntil([&] { return streaming(live.layer()); }, std::chrono::seconds(20)))
    r.notes.push_back("not every device was streaming after 20 s");
  const Instant origin = runner.now();
  subject.setStart(origin);
  obs.snapshotCounters();
  std::uint64_t emittedAtStart[4] = {0, 0, 0, 0};
  if (auto* emu = live.emulators()) {
    emittedAtStart[0] = emu->flockRecordsSent();
    emittedAtStart[1] = emu->gloveRecordsSent(body::Side::Left);
    emittedAtStart[2] = emu->gloveRecordsSent(body::Side::Right);
    emittedAtStart[3] = emu->eyeRecordsSent();
  }
  obs.begin(origin);
  Director director(runner, l, origin, r);
  server::ClientOptions co;
  co.connect = live.endpoint();
  co.config = {body::kMaskAll, bms::toMilliHz(l.rig.modelUpdateHz), bms::Mode::Stream};
  bms::ClientSession::Handlers handlers;
  handlers.sample = [&](const bms::BodySample& s) { obs.onClientSample(s, director.mc); };
  Status cs;
  auto client = server::BodyModelClient::open(runner, co, handlers, cs);
  if (!cs) return {cs.code(), "BMS client: " + cs.reason()};

  Status faultStatus;
  for (const auto& f : l.scenario.faults) {
    const std::string device = deviceOfTarget(f.isLineFault() ? f.link : f.device);
    if (f.isLineFault() || !scripted || !live.emulators()) {
      r.notes.push_back("fault '" + f.label + "' not applied: " +
                        (f.isLineFault() ? "line faults run in virtual time only"
                                         : "the device is not emulated"));
      continue;
    }
    const Instant at = origin + fromSeconds(f.atSeconds);
    obs.fault(f, at, device);
    runner.scheduleAt(at, [&, f] {
      const Status s = applyDeviceFault(*live.emulators(), runner, f);
      if (!s && faultStatus) faultStatus = s;
    });
  }
  const Instant end = origin + fromSeconds(l.scenario.durationSeconds);
  PeriodicTimer tick(runner);
  tick.startHz(origin + std::chrono::seconds(1), 1.0, [&](std::int64_t, Instant) {
    if (o.progress) {
      RunResult partial = r;
      obs.progress(partial, runner.now());
      o.progress(partial, toSeconds(runner.now() - origin));
    }
  });
  runner.runUntil([&] { return runner.now() >= end; },
                  fromSeconds(l.scenario.durationSeconds + 10.0));
  tick.stop();
  if (!faultStatus) return faultStatus;
  obs.finish(std::min(runner.now(), end));
  if (auto* emu = live.emulators()) {
    emitted(obs, *emu);
    for (std::size_t i = 0; i < r.devices.size(); ++i) {
      const auto k = static_cast<std::size_t>(obs.setup()[i].id);
      r.devices[i].emitted -= std::min(r.devices[i].emitted, emittedAtStart[k]);
    }
  }
  client->close();
  live.stop();
  return Status::ok();
}

}  // namespace

Status runScenario(const LoadedScenario& l, const RunOptions& o, RunResult* out) {
  RunResult r;
  header(l, o, r);
  const auto wall0 = std::chrono::steady_clock::now();
  const double cpu0 = cpuSeconds();
  const Status s = o.mode == RunMode::Virtual ? runVirtual(l, o, r) : runLive(l, o, r);
  if (!s) return s;
  r.wall.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  r.wall.cpuSeconds = cpuSeconds() - cpu0;
  r.wall.scenarioSecondsPerCpuSecond =
      r.wall.cpuSeconds > 0 ? r.durationSeconds / r.wall.cpuSeconds : 0.0;
  JudgeOptions jo;
  jo.scriptedSubject = o.mode != RunMode::AgainstRig;
  judge(l.scenario, r, jo);
  *out = std::move(r);
  return Status::ok();
}

}  // namespace director::scenario

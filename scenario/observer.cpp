// SPDX-License-Identifier: MIT
/// @file
/// @brief The run's figures: per-device rates, latency stages, stale
///        frames, angles against the script, fault recoveries (observer.hpp).
#include "scenario/observer.hpp"

#include <algorithm>
#include <cmath>

#include "core/bms/client_session.hpp"
#include "core/body/kinematics.hpp"
#include "core/device/faults.hpp"

namespace director::scenario {
namespace {

double seconds(Instant t, Instant origin) { return toSeconds(t - origin); }
double ms(Duration d) { return toSeconds(d) * 1000.0; }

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

}  // namespace

Observer::Observer(const LoadedScenario& l, RunResult& result, rig::DeviceLayer& layer,
                   const motion::ScriptedSubject* subject)
    : l_(l), r_(result), layer_(layer), subject_(subject) {
  for (const auto& a : layer_.adapters()) {
    DeviceSetup s;
    s.name = a->name();
    s.kind = std::string(a->kind());
    s.link = a->budgetLabel();
    s.nominalHz = a->nominalRateHz();
    s.units = a->units();
    s.unitsPerLink = a->unitsPerLink();
    s.baud = a->baud();
    s.specRecordBytes = a->specRecordBytes();
    s.parts = a->parts();
    s.sources = a->sources();
    DeviceFigures d;
    d.name = s.name;
    d.kind = s.kind;
    d.link = s.link;
    d.nominalHz = s.nominalHz;
    d.baud = s.baud;
    r_.devices.push_back(d);
    setup_.push_back(std::move(s));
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

void Observer::begin(Instant origin, const std::vector<std::uint64_t>& emittedAtStart) {
  for (const auto& s : setup_) countersAtStart_.push_back(layer_.status(s.name).counters);
  emittedAtStart_ = emittedAtStart;
  origin_ = origin;
  begun_ = true;
}

void Observer::onSample(const rig::SampleEvent& e) {
  if (!begun_) return;
  const std::size_t i = e.index;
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

void Observer::onFrame(const body::BodyFrame& f) {
  if (!begun_) return;
  ++published_;
  if (!firstPublished_) firstPublished_ = f.sequence;
  const body::PartMask stale = effectiveStale(f);
  const auto oldest = oldestSamples(f);
  for (std::size_t i = 0; i < setup_.size(); ++i) {
    if (stale & setup_[i].parts) ++r_.devices[i].staleFrames;
  }
  for (std::size_t p = 0; p < body::kPartCount; ++p)
    if (oldest[p] && !(stale & body::maskOf(static_cast<body::Part>(p))))
      model_.push_back(ms(f.updatedAt - *oldest[p]));
  // The newest sample: counted once per device, in the first frame that
  // carries it.
  auto newest = newestSamples(f);
  for (std::size_t i = 0; i < setup_.size(); ++i) {
    auto& pd = perDevice_[i];
    if (!newest[i] || (pd.newestPublished && *newest[i] <= *pd.newestPublished)) continue;
    pd.newestPublished = newest[i];
    pd.modelNewest.push_back(ms(f.updatedAt - *newest[i]));
    modelNewest_.push_back(pd.modelNewest.back());
  }
  oldest_[f.sequence] = {oldest, stale, std::move(newest)};
  while (oldest_.size() > 512) oldest_.erase(oldest_.begin());
  if (subject_) compareAngles(f, stale, oldest);
}

// The devices a part's values come from: those feeding one of its sources.
std::vector<std::size_t> Observer::devicesOfPart(body::Part part) const {
  std::vector<std::size_t> out;
  const auto sources = rig::partSources(part);
  for (std::size_t i = 0; i < setup_.size(); ++i) {
    const auto& mine = setup_[i].sources;
    if (std::any_of(sources.begin(), sources.end(), [&](rig::BodySource s) {
          return std::find(mine.begin(), mine.end(), s) != mine.end();
        }))
      out.push_back(i);
  }
  return out;
}

// The oldest sample instant per part; where the model left it unset (a
// part whose other device is not in the rig), the oldest of the newest
// samples of the part's devices that are present.
std::array<std::optional<Instant>, body::kPartCount> Observer::oldestSamples(
    const body::BodyFrame& f) const {
  auto out = f.oldestSampleAt;
  for (std::size_t p = 0; p < body::kPartCount; ++p) {
    if (out[p]) continue;
    for (std::size_t i : devicesOfPart(static_cast<body::Part>(p))) {
      if (!perDevice_[i].lastSampleAt) continue;
      if (!out[p] || *perDevice_[i].lastSampleAt < *out[p]) out[p] = perDevice_[i].lastSampleAt;
    }
  }
  return out;
}

std::vector<std::optional<Instant>> Observer::newestSamples(const body::BodyFrame& f) const {
  std::vector<std::optional<Instant>> out(setup_.size());
  for (std::size_t i = 0; i < setup_.size(); ++i) {
    for (rig::BodySource src : setup_[i].sources) {
      const auto& at = f.newestArrivedAt[static_cast<std::size_t>(src)];
      if (at && (!out[i] || *at > *out[i])) out[i] = at;
    }
  }
  return out;
}

// The frame's stale parts, except those stale only because a source they
// also draw on has no device in the rig (a flock alone still moves the
// arms): such a part counts as fresh while every device of it is.
body::PartMask Observer::effectiveStale(const body::BodyFrame& f) const {
  body::PartMask stale = f.stale;
  for (std::size_t p = 0; p < body::kPartCount; ++p) {
    const auto part = static_cast<body::Part>(p);
    if (!(stale & body::maskOf(part))) continue;
    bool absent = false;
    for (rig::BodySource s : rig::partSources(part)) {
      absent = absent || std::none_of(setup_.begin(), setup_.end(), [&](const DeviceSetup& d) {
                 return std::find(d.sources.begin(), d.sources.end(), s) != d.sources.end();
               });
    }
    const auto present = devicesOfPart(part);
    const bool presentFresh = std::all_of(present.begin(), present.end(), [&](std::size_t i) {
      return !layer_.status(setup_[i].name).stale;
    });
    if (absent && !present.empty() && presentFresh) stale &= ~body::maskOf(part);
  }
  return stale;
}

void Observer::onClientSample(const bms::BodySample& s, control::MasterController& mc) {
  if (!begun_) return;
  const auto& rec = s.record;
  if (!firstClient_) firstClient_ = rec.frameSequence;
  lastClient_ = rec.frameSequence;
  ++clientRecords_;
  clientLatency_.push_back(ms(s.receivedAt - rec.modelUpdatedAt));
  if (auto it = oldest_.find(rec.frameSequence); it != oldest_.end()) {
    const auto& [oldest, stale, newest] = it->second;
    // The age of the newest sample of each device, in the first record
    // that brings it to this client (a record the client's rate skipped
    // hands its samples to the next one, which then counts them).
    for (std::size_t i = 0; i < setup_.size() && i < newest.size(); ++i) {
      auto& pd = perDevice_[i];
      if (!newest[i] || (pd.newestAtClient && *newest[i] <= *pd.newestAtClient)) continue;
      pd.newestAtClient = newest[i];
      pd.endToEndNewest.push_back(ms(s.receivedAt - *newest[i]));
      endToEndNewest_.push_back(pd.endToEndNewest.back());
    }
    for (std::size_t p = 0; p < body::kPartCount; ++p) {
      if (!oldest[p] || (stale & body::maskOf(static_cast<body::Part>(p)))) continue;
      const double e2e = ms(s.receivedAt - *oldest[p]);
      endToEnd_.push_back(e2e);
      for (std::size_t i = 0; i < setup_.size(); ++i)
        if (setup_[i].parts & body::maskOf(static_cast<body::Part>(p)))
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

void Observer::fault(const FaultSpec& spec, Instant at, const std::string& device) {
  FaultRecord f;
  f.at = toSeconds(spec.fault.at);
  f.target = spec.link.empty() ? spec.device : spec.link;
  f.kind = spec.fault.kind;
  f.label = spec.label;
  f.device = device;
  r_.faults.push_back(f);
  // A fault that lasts (silence, unplug, stall, blink: it takes `for`)
  // ends `for` after it fires; recovery counts from there.
  const device::FaultKindInfo* info = spec.kindInfo();
  const bool lasting = info && (info->params & device::kParamFor);
  faultEnds_.push_back(at + (lasting ? spec.fault.lasting() : Duration{}));
}

void Observer::finish(Instant end, const std::vector<std::uint64_t>& emitted) {
  segmenter_->flush(end);
  const double span = seconds(end, origin_);
  for (std::size_t i = 0; i < setup_.size(); ++i) {
    auto& d = r_.devices[i];
    auto& pd = perDevice_[i];
    const double units = setup_[i].units;
    d.received = pd.samples;
    d.deliveredHz = span > 0 ? static_cast<double>(pd.samples) / units / span : 0.0;
    for (std::size_t w = 0; w < pd.perSecond.size() && static_cast<double>(w) + 1.0 <= span + 1e-9; ++w)
      d.rateSeries.push_back({static_cast<double>(w) + 0.5, pd.perSecond[w] / units});
    const device::Counters c = layer_.status(setup_[i].name).counters.since(countersAtStart_[i]);
    d.lost = c.recordsLost;
    d.resyncs = c.resyncs;
    d.resets = c.reinitialisations;
    d.reconnections = c.reconnections;
    if (i < emitted.size()) {
      const std::uint64_t before = i < emittedAtStart_.size() ? emittedAtStart_[i] : 0;
      d.emitted = emitted[i] - std::min(emitted[i], before);
    }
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
    stage(d.name, "model-newest", pd.modelNewest);
    stage(d.name, "end-to-end-newest", pd.endToEndNewest);
    stage(d.name, "interval", d.interArrivalMs);
    // Line budget per link.
    RunResult::LinkBudget b;
    b.link = setup_[i].link;
    b.baud = d.baud;
    b.capacityBytesPerSecond = d.baud / 10.0;
    b.neededBytesPerSecond = d.recordBytes * d.nominalHz * setup_[i].unitsPerLink;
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
  stage("all", "model-newest", modelNewest_);
  stage("all", "end-to-end-newest", endToEndNewest_);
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
  r_.bodyFrames = firstClient_ && firstPublished_ ? published_ - (*firstClient_ - *firstPublished_)
                                                  : published_;
  for (std::size_t a = 0; a < r_.angles.size(); ++a)
    r_.angles[a].rmsErrorDeg = n_[a] ? std::sqrt(sq_[a] / static_cast<double>(n_[a])) : 0.0;
}

std::size_t Observer::indexOfName(const std::string& name) const {
  for (std::size_t i = 0; i < setup_.size(); ++i)
    if (setup_[i].name == name) return i;
  return setup_.size();
}

void Observer::progress(RunResult& partial, Instant now) const {
  partial.devices = r_.devices;
  const double span = std::max(1e-9, seconds(now, origin_));
  for (std::size_t i = 0; i < setup_.size(); ++i) {
    partial.devices[i].deliveredHz =
        static_cast<double>(perDevice_[i].samples) / setup_[i].units / span;
  }
}

void Observer::stage(const std::string& device, const std::string& name,
                     const std::vector<double>& samples) {
  StageFigures s;
  s.device = device;
  s.stage = name;
  s.samplesMs = samples;
  s.ms = distributionOf(samples);
  r_.latency.push_back(std::move(s));
}

void Observer::compareAngles(const body::BodyFrame& f, body::PartMask stale,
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

}  // namespace director::scenario

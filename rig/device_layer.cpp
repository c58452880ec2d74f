// SPDX-License-Identifier: MIT
#include "rig/device_layer.hpp"

#include <cmath>
#include <deque>

#include "core/body/layout.hpp"
#include "core/body/ranges.hpp"
#include "drivers/cyberglove/session.hpp"
#include "drivers/eyetracker/session.hpp"
#include "drivers/flock_of_birds/session.hpp"
#include "rig/emulated_rig.hpp"

namespace director::rig {
namespace {

// The body model's sources (the devices its parts depend on).
enum Source : std::size_t {
  kNeck,
  kLeftCuff,
  kRightCuff,
  kHead,
  kLeftGloveSource,
  kRightGloveSource,
  kEyeSource,
  kSourceCount
};
constexpr int kNoSource = -1;

Source siteSource(body::Site site) {
  switch (site) {
    case body::Site::NeckBase:
      return kNeck;
    case body::Site::LeftCuff:
      return kLeftCuff;
    case body::Site::RightCuff:
      return kRightCuff;
    case body::Site::HeadBand:
      return kHead;
  }
  return kNeck;
}

// docs/body-model.md § The update cycle: which sources each part depends on.
struct PartSources {
  body::Part part;
  std::initializer_list<Source> sources;
};
const PartSources kPartSources[] = {
    {body::Part::LeftArm, {kNeck, kLeftCuff, kLeftGloveSource}},
    {body::Part::LeftHand, {kLeftGloveSource, kLeftCuff}},
    {body::Part::RightArm, {kNeck, kRightCuff, kRightGloveSource}},
    {body::Part::RightHand, {kRightGloveSource, kRightCuff}},
    {body::Part::Eye, {kEyeSource, kHead, kNeck}},
    {body::Part::Head, {kNeck, kHead}},
    {body::Part::Torso, {kNeck}},
};

// Sample instants of the last second, for the live rate.
class RateMeter {
 public:
  void add(Instant t) {
    instants_.push_back(t);
    trim(t);
  }
  [[nodiscard]] double hz(Instant now) {
    trim(now);
    if (instants_.size() < 2) return 0.0;
    const double span = toSeconds(instants_.back() - instants_.front());
    return span > 0 ? static_cast<double>(instants_.size() - 1) / span : 0.0;
  }

 private:
  void trim(Instant now) {
    while (!instants_.empty() && instants_.front() < now - std::chrono::seconds(1))
      instants_.pop_front();
  }
  std::deque<Instant> instants_;
};

fob::Hemisphere flockHemisphere(body::Hemisphere h) {
  switch (h) {
    case body::Hemisphere::Forward:
      return fob::Hemisphere::Forward;
    case body::Hemisphere::Aft:
      return fob::Hemisphere::Aft;
    case body::Hemisphere::Upper:
      return fob::Hemisphere::Upper;
    case body::Hemisphere::Lower:
      return fob::Hemisphere::Lower;
    case body::Hemisphere::Left:
      return fob::Hemisphere::Left;
    case body::Hemisphere::Right:
      return fob::Hemisphere::Right;
  }
  return fob::Hemisphere::Forward;
}

bms::Ranges rangesFor(const body::Rig& rig, const body::SubjectCalibration& calibration) {
  bms::Ranges ranges;
  for (std::size_t p = 0; p < body::kPartCount; ++p) {
    for (const body::Field& f : body::partLayout(static_cast<body::Part>(p))) {
      const body::Range r = body::fieldRange(f, calibration.body, rig.standingCm);
      ranges.set(f, bms::Range{r.min, r.max});
    }
  }
  return ranges;
}

}  // namespace

std::string_view deviceName(DeviceId id) {
  switch (id) {
    case DeviceId::Flock:
      return "flock";
    case DeviceId::LeftGlove:
      return "glove-left";
    case DeviceId::RightGlove:
      return "glove-right";
    case DeviceId::Eye:
      return "eye";
  }
  return "?";
}

struct DeviceLayer::Impl {
  Impl(Executor& executor, const RigFile& rigFile, body::SubjectCalibration calibration,
       HostLinks hostLinks)
      : ex(executor),
        rig(rigFile),
        model(rigFile.body, calibration, rigFile.filters),
        links(std::move(hostLinks)),
        updateTimer(executor) {
    bms::SourceInfo info;
    info.ranges = rangesFor(rig.body, calibration);
    info.nominalRateHz = rig.modelUpdateHz;
    info.rig = rig.name;
    info.subject = calibration.subject;
    hub.setInfo(std::move(info));
    for (const body::BirdBinding& b : rig.body.birds) unitSource[b.unit] = siteSource(b.site);
    buildSessions();
  }

  // Every session's events, as they come: only the device's name is added.
  void forward(DeviceId id, const device::Event& e) {
    if (!eventHandler) return;
    device::Event out = e;
    out.device = std::string(deviceName(id));
    eventHandler(out);
  }

  void emitStale(DeviceId id, bool stale, Instant at, std::string text) {
    if (!eventHandler) return;
    device::Event e;
    e.device = std::string(deviceName(id));
    e.kind = stale ? device::EventKind::Stale : device::EventKind::Fresh;
    e.severity = stale ? device::Severity::Warning : device::Severity::Info;
    e.name = stale ? "stale" : "fresh";
    e.at = at;
    e.text = std::move(text);
    eventHandler(e);
  }

  void sampleSeen(DeviceId device, int unit, std::uint64_t sequence, const SampleTiming& timing,
                  int source) {
    rates[static_cast<std::size_t>(device)].add(ex.now());
    // source: the body-model source the sample fed, or kNoSource.
    if (source >= 0) lastSample[static_cast<std::size_t>(source)] = ex.now();
    if (sampleHandler) sampleHandler(SampleEvent{device, unit, sequence, timing});
  }

  void buildSessions() {
    if (rig.flock && !links.flock.empty()) {
      const FlockSpec& f = *rig.flock;
      fob::SessionConfig c;
      const bool perUnit = links.flock.size() > 1;
      c.configuration =
          perUnit ? fob::Configuration::FlockPortPerBird : fob::Configuration::FlockOnePort;
      c.birds = f.birds;
      c.erc = f.erc;
      c.format = f.format;
      c.hemisphere = flockHemisphere(rig.body.transmitter.hemisphere);
      c.mode = fob::DataMode::Stream;
      c.reportRate = f.reportRate;
      c.measurementRateHz = f.measurementRateHz;
      // §5.1: the rig's full scale; an ERC is always 144 in.
      c.positionScale72 = !f.erc && rig.body.transmitter.fullScaleInch == 72.0;
      c.line = flockLine(f);
      if (rig.watchdog) c.watchdogTimeout = *rig.watchdog;
      bool allLinks = true;
      for (link::HostEnd* h : links.flock) allLinks = allLinks && h != nullptr;
      if (allLinks) {
        flock = std::make_unique<fob::Session>(ex, links.flock, c);
        flock->onSample([this](const fob::Sample& s) { flockSample(s); });
        flock->onEvent([this](const device::Event& e) { forward(DeviceId::Flock, e); });
      }
    }
    for (const GloveSpec& g : rig.gloves) {
      const auto i = static_cast<std::size_t>(g.side);
      if (!links.glove[i]) continue;
      glove::SessionConfig c;
      c.name = std::string(deviceName(gloveDevice(g.side)));
      c.expectedHand = g.side == body::Side::Left ? glove::Hand::Left : glove::Hand::Right;
      c.line = gloveLine(g);
      c.mode = glove::SessionMode::Stream;
      c.rateHz = g.rateHz;
      if (rig.watchdog) c.watchdog = *rig.watchdog;
      gloves[i] = std::make_unique<glove::Session>(ex, *links.glove[i], c);
      const body::Side side = g.side;
      gloves[i]->onSample([this, side](const glove::Sample& s) { gloveSample(side, s); });
      gloves[i]->onEvent(
          [this, side](const device::Event& e) { forward(gloveDevice(side), e); });
    }
    if (rig.eye && links.eye) {
      eye::SessionConfig c;
      c.protocol = rig.eye->protocol;
      c.rateHz = rig.eye->rateHz;
      c.line = eyeLine(*rig.eye);
      if (rig.watchdog) c.watchdogTimeout = *rig.watchdog;
      eyeSession = std::make_unique<eye::Session>(ex, *links.eye, c);
      eyeSession->onSample([this](const eye::EyeSample& s) { eyeSample(s); });
      eyeSession->onEvent([this](const device::Event& e) { forward(DeviceId::Eye, e); });
    }
  }

  // --- samples: driver types → body model inputs (core/body/inputs.hpp) -----------------

  void flockSample(const fob::Sample& s) {
    lastFlock = ex.now();
    const auto rotation = s.rotation();
    const auto it = unitSource.find(s.address);
    const int source = it == unitSource.end() ? kNoSource : static_cast<int>(it->second);
    if (s.positionIn && rotation) {
      body::BirdSample b;
      const auto& p = *s.positionIn;
      b.position = body::Vec3(p[0], p[1], p[2]);
      b.unit = body::LengthUnit::Inch;
      for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c)
          b.R_X_S(r, c) = (*rotation)[static_cast<std::size_t>(r * 3 + c)];
      }
      b.measuredAt = s.timing.measured.value_or(s.timing.firstByte);
      model.addBird(s.address, b);
      if (inputHandler) inputHandler(BodyInput{DeviceId::Flock, s.address, b});
      sampleSeen(DeviceId::Flock, s.address, s.sequence, s.timing, source);
    } else {
      sampleSeen(DeviceId::Flock, s.address, s.sequence, s.timing, kNoSource);
    }
  }

  void gloveSample(body::Side side, const glove::Sample& s) {
    const Source source = side == body::Side::Left ? kLeftGloveSource : kRightGloveSource;
    const bool plugged = s.plugged();
    if (plugged) {
      body::GloveSample g;
      g.count = s.count;
      for (std::size_t k = 0; k < s.count && k < g.raw.size(); ++k) g.raw[k] = s.raw[k];
      g.measuredAt = s.timing.measured.value_or(s.timing.firstByte);
      model.addGlove(side, g);
      if (inputHandler) inputHandler(BodyInput{gloveDevice(side), 0, g});
    }
    // An unplugged glove's records carry no angles: its parts go stale.
    sampleSeen(gloveDevice(side), 0, s.sequence, s.timing,
               plugged ? static_cast<int>(source) : kNoSource);
  }

  void eyeSample(const eye::EyeSample& s) {
    body::EyeSample e;
    e.measuredAt = s.timing.measured.value_or(s.timing.firstByte);
    if (s.lossOfTrack) {
      e.tracking = false;
    } else if (s.pupil && s.cornealReflection) {
      e.pupilH = s.pupil->h;
      e.pupilV = s.pupil->v;
      e.crH = s.cornealReflection->h;
      e.crV = s.cornealReflection->v;
    } else if (const auto g = s.gazeSignal()) {
      // A layout without pupil and CR channels (or ASL): the gaze signal is
      // already the pupil-minus-CR vector the calibration works in.
      e.pupilH = g->h;
      e.pupilV = g->v;
    } else {
      e.tracking = false;
    }
    model.addEye(e);
    if (inputHandler) inputHandler(BodyInput{DeviceId::Eye, 0, e});
    // A blink is data (the eye is shut), not silence: the part stays fresh.
    sampleSeen(DeviceId::Eye, 0, s.index, s.timing, kEyeSource);
  }

  // --- the update cycle (thesis 3.2.2 f) ---------------------------------------------

  [[nodiscard]] Duration periodOf(DeviceId id) const {
    double hz = 0;
    switch (id) {
      case DeviceId::Flock:
        hz = rig.flock ? rig.flock->measurementRateHz / rig.flock->reportRate : 0;
        break;
      case DeviceId::LeftGlove:
      case DeviceId::RightGlove: {
        const GloveSpec* g =
            rig.glove(id == DeviceId::LeftGlove ? body::Side::Left : body::Side::Right);
        hz = g ? g->rateHz : 0;
        break;
      }
      case DeviceId::Eye:
        hz = rig.eye ? rig.eye->rateHz : 0;
        break;
    }
    return hz > 0 ? fromSeconds(1.0 / hz) : Duration::zero();
  }

  [[nodiscard]] Duration staleAfter(DeviceId id) const {
    if (rig.staleAfter) return *rig.staleAfter;
    return std::max<Duration>(3 * periodOf(id) + fromSeconds(1.0 / rig.modelUpdateHz),
                              std::chrono::milliseconds(100));
  }

  [[nodiscard]] static DeviceId deviceOf(Source s) {
    switch (s) {
      case kLeftGloveSource:
        return DeviceId::LeftGlove;
      case kRightGloveSource:
        return DeviceId::RightGlove;
      case kEyeSource:
        return DeviceId::Eye;
      default:
        return DeviceId::Flock;
    }
  }

  [[nodiscard]] bool sourceFresh(Source s, Instant now) const {
    const auto& last = lastSample[s];
    return last && now - *last <= staleAfter(deviceOf(s));
  }

  [[nodiscard]] bool hasDevice(DeviceId id) const {
    switch (id) {
      case DeviceId::Flock:
        return flock != nullptr;
      case DeviceId::LeftGlove:
        return gloves[0] != nullptr;
      case DeviceId::RightGlove:
        return gloves[1] != nullptr;
      case DeviceId::Eye:
        return eyeSession != nullptr;
    }
    return false;
  }

  // A device is stale when one of the sources it feeds is (for the flock:
  // any bound bird).
  [[nodiscard]] bool deviceStale(DeviceId id, Instant now) const {
    switch (id) {
      case DeviceId::Flock: {
        if (unitSource.empty()) return !lastFlock || now - *lastFlock > staleAfter(id);
        for (const auto& [unit, source] : unitSource) {
          if (!sourceFresh(source, now)) return true;
        }
        return false;
      }
      case DeviceId::LeftGlove:
        return !sourceFresh(kLeftGloveSource, now);
      case DeviceId::RightGlove:
        return !sourceFresh(kRightGloveSource, now);
      case DeviceId::Eye:
        return !sourceFresh(kEyeSource, now);
    }
    return true;
  }
  void update(Instant) {
    const Instant now = ex.now();
    body::BodyFrame frame = model.update(now);
    body::PartMask stale = 0;
    for (const PartSources& p : kPartSources) {
      bool fresh = true;
      for (Source s : p.sources) fresh = fresh && sourceFresh(s, now);
      if (!fresh) stale |= body::maskOf(p.part);
    }
    frame.stale = stale;
    for (std::size_t d = 0; d < kDeviceCount; ++d) {
      const auto id = static_cast<DeviceId>(d);
      if (!hasDevice(id)) continue;
      const bool isStale = deviceStale(id, now);
      if (isStale != stale_[d]) {
        stale_[d] = isStale;
        if (isStale) {
          emitStale(id, true, now,
                    "no data for " +
                        std::to_string(
                            std::chrono::duration_cast<std::chrono::milliseconds>(staleAfter(id))
                                .count()) +
                        " ms: its parts are marked stale");
        } else {
          emitStale(id, false, now, "data flowing: its parts are fresh");
        }
      }
    }
    hub.publish(frame);
    if (frameHandler) frameHandler(frame);
  }

  [[nodiscard]] const device::Session* sessionOf(DeviceId id) const {
    switch (id) {
      case DeviceId::Flock:
        return flock.get();
      case DeviceId::LeftGlove:
        return gloves[0].get();
      case DeviceId::RightGlove:
        return gloves[1].get();
      case DeviceId::Eye:
        return eyeSession.get();
    }
    return nullptr;
  }

  [[nodiscard]] DeviceStatus statusOf(DeviceId id) const {
    DeviceStatus st;
    st.id = id;
    st.name = std::string(deviceName(id));
    const auto d = static_cast<std::size_t>(id);
    st.rateHz = rates[d].hz(ex.now());
    st.stale = deviceStale(id, ex.now());
    if (const device::Session* s = sessionOf(id)) {
      st.state = std::string(s->stateText());
      st.deviceState = s->state();
      st.counters = s->counters();
    }
    if (id == DeviceId::Flock) st.rateHz /= std::max(1, rig.flock ? rig.flock->birds : 1);
    return st;
  }

  Executor& ex;
  RigFile rig;
  body::BodyModel model;
  bms::FrameHub hub;
  HostLinks links;
  std::unique_ptr<fob::Session> flock;
  std::array<std::unique_ptr<glove::Session>, body::kSideCount> gloves;
  std::unique_ptr<eye::Session> eyeSession;
  PeriodicTimer updateTimer;
  std::map<int, Source> unitSource;
  std::array<std::optional<Instant>, kSourceCount> lastSample{};
  std::optional<Instant> lastFlock;
  mutable std::array<RateMeter, kDeviceCount> rates;
  std::array<bool, kDeviceCount> stale_{true, true, true, true};
  bool running = false;
  SampleHandler sampleHandler;
  EventHandler eventHandler;
  FrameHandler frameHandler;
  InputHandler inputHandler;
};

DeviceLayer::DeviceLayer(Executor& executor, const RigFile& rig,
                         body::SubjectCalibration calibration, HostLinks links)
    : impl_(std::make_unique<Impl>(executor, rig, std::move(calibration), std::move(links))) {}

DeviceLayer::~DeviceLayer() = default;

Status DeviceLayer::start() {
  Impl& m = *impl_;
  if (m.running) return Status::ok();
  Status result;
  if (m.rig.flock && !m.flock)
    result = {Errc::InvalidArgument, "flock: no host link for every port"};
  if (m.flock) {
    if (Status s = m.flock->start(); !s && result)
      result = Status(s.code(), "flock: " + s.reason());
  }
  for (const GloveSpec& g : m.rig.gloves) {
    auto& session = m.gloves[static_cast<std::size_t>(g.side)];
    if (session) {
      if (Status s = session->start(); !s && result)
        result = Status(s.code(), std::string(deviceName(gloveDevice(g.side))) + ": " + s.reason());
    } else if (result)
      result = {Errc::InvalidArgument,
                std::string(deviceName(gloveDevice(g.side))) + ": no host link"};
  }
  if (m.rig.eye) {
    if (m.eyeSession) {
      if (Status s = m.eyeSession->start(); !s && result)
        result = Status(s.code(), "eye: " + s.reason());
    } else if (result) {
      result = {Errc::InvalidArgument, "eye: no host link"};
    }
  }
  m.running = true;
  m.updateTimer.startHz(m.ex.now() + fromSeconds(1.0 / m.rig.modelUpdateHz), m.rig.modelUpdateHz,
                        [&m](std::int64_t k, Instant at) {
                          (void)k;
                          m.update(at);
                        });
  return result;
}

void DeviceLayer::stop() {
  Impl& m = *impl_;
  if (!m.running) return;
  m.running = false;
  m.updateTimer.stop();
  if (m.flock) (void)m.flock->stop();
  for (auto& g : m.gloves) {
    if (g) (void)g->stop();
  }
  if (m.eyeSession) (void)m.eyeSession->stop();
}

bool DeviceLayer::running() const {
  return impl_->running;
}
bms::FrameHub& DeviceLayer::frames() {
  return impl_->hub;
}
const body::BodyModel& DeviceLayer::model() const {
  return impl_->model;
}
body::BodyModel& DeviceLayer::model() {
  return impl_->model;
}

std::vector<DeviceStatus> DeviceLayer::status() const {
  std::vector<DeviceStatus> out;
  for (DeviceId id : devices()) out.push_back(impl_->statusOf(id));
  return out;
}
DeviceStatus DeviceLayer::status(DeviceId id) const {
  return impl_->statusOf(id);
}

std::vector<DeviceId> DeviceLayer::devices() const {
  std::vector<DeviceId> out;
  for (std::size_t d = 0; d < kDeviceCount; ++d) {
    if (impl_->hasDevice(static_cast<DeviceId>(d))) out.push_back(static_cast<DeviceId>(d));
  }
  return out;
}

Duration DeviceLayer::staleAfter(DeviceId id) const {
  return impl_->staleAfter(id);
}
void DeviceLayer::onSample(SampleHandler handler) {
  impl_->sampleHandler = std::move(handler);
}
void DeviceLayer::onDeviceEvent(EventHandler handler) {
  impl_->eventHandler = std::move(handler);
}
void DeviceLayer::onFrame(FrameHandler handler) {
  impl_->frameHandler = std::move(handler);
}

void DeviceLayer::onBodyInput(InputHandler handler) {
  impl_->inputHandler = std::move(handler);
}

}  // namespace director::rig

// SPDX-License-Identifier: MIT
/// @file
/// @brief The device layer over the adapters: sessions, body-model feeds,
///        staleness, the updates (on sample or the fixed cycle) and the
///        status lines (device_layer.hpp).
#include "rig/device_layer.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <deque>
#include <map>

#include "core/body/layout.hpp"
#include "core/body/ranges.hpp"

namespace director::rig {
namespace {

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

constexpr std::size_t kNone = static_cast<std::size_t>(-1);

}  // namespace

struct DeviceLayer::Impl {
  // One device of the rig: its adapter, its session (if its links are
  // there) and what the layer keeps about it.
  struct Slot final : BodyFeed {
    Impl* layer = nullptr;
    std::size_t index = 0;
    const DeviceAdapter* adapter = nullptr;
    std::unique_ptr<device::Session> session;
    std::vector<BodySource> sources;
    std::optional<Instant> lastSample;
    mutable RateMeter rate;
    bool stale = true;

    void bird(int unit, const body::BirdSample& s) override {
      layer->model.addBird(unit, s);
      if (layer->inputHandler) layer->inputHandler(BodyInput{adapter->name(), unit, s});
      if (auto it = layer->unitSite.find(unit); it != layer->unitSite.end())
        layer->fed(it->second);
    }
    void glove(body::Side side, const body::GloveSample& s) override {
      layer->model.addGlove(side, s);
      if (layer->inputHandler) layer->inputHandler(BodyInput{adapter->name(), 0, s});
      layer->fed(gloveSource(side));
    }
    void eye(const body::EyeSample& s) override {
      layer->model.addEye(s);
      if (layer->inputHandler) layer->inputHandler(BodyInput{adapter->name(), 0, s});
      layer->fed(BodySource::Eye);
    }
    void seen(int unit, std::uint64_t sequence, const SampleTiming& timing) override {
      const Instant now = layer->ex.now();
      lastSample = now;
      rate.add(now);
      if (layer->sampleHandler)
        layer->sampleHandler(SampleEvent{adapter->name(), index, unit, sequence, timing});
      if (layer->onSampleMode()) layer->sampleDone(*this);
    }

    // On sample: the sources fed since this device's last set ended, and
    // whether one of them was fed again before the set was complete.
    body::SourceMask pending = 0;
    bool repeated = false;
  };

  Impl(Executor& executor, const RigFile& rigFile, body::SubjectCalibration calibration,
       HostLinks hostLinks)
      : ex(executor),
        rig(rigFile),
        model(rigFile.body, calibration, rigFile.filters),
        adapters(adaptersOf(rigFile)),
        updateTimer(executor),
        staleTimer(executor) {
    bms::SourceInfo info;
    info.ranges = rangesFor(rig.body, calibration);
    info.nominalRateHz = rig.frameRateHz();
    info.rig = rig.name;
    info.subject = calibration.subject;
    hub.setInfo(std::move(info));
    for (const body::BirdBinding& b : rig.body.birds) unitSite[b.unit] = siteSource(b.site);
    sourceOwner.fill(kNone);
    slots.resize(adapters.size());
    for (std::size_t i = 0; i < adapters.size(); ++i) {
      Slot& s = slots[i];
      s.layer = this;
      s.index = i;
      s.adapter = adapters[i].get();
      s.sources = s.adapter->sources();
      for (BodySource src : s.sources) sourceOwner[static_cast<std::size_t>(src)] = i;
      const std::vector<link::HostEnd*> ends = i < hostLinks.size() ? hostLinks[i]
                                                                    : std::vector<link::HostEnd*>{};
      if (ends.size() != s.adapter->links().size()) continue;
      s.session = s.adapter->openSession(ex, ends, s);
      if (s.session) {
        s.session->onEvent([this, i](const device::Event& e) { forward(i, e); });
      }
    }
  }

  void fed(BodySource source) {
    const auto k = static_cast<std::size_t>(source);
    lastFed[k] = ex.now();
    if (sourceOwner[k] == kNone) return;
    Slot& owner = slots[sourceOwner[k]];
    if (owner.pending & body::maskOf(source)) owner.repeated = true;
    owner.pending |= body::maskOf(source);
  }

  [[nodiscard]] bool onSampleMode() const {
    return rig.modelUpdate.mode == UpdateMode::OnSample;
  }

  // On sample, after each driver sample: a device's set is complete when
  // every source it feeds has been fed since its last set (a flock's birds
  // of one measurement cycle, a glove's or the eye's one record), or when
  // one of them is fed again first (a bird is missing: the set is what
  // came). Then the model updates the parts those sources feed, now, and
  // the frame is published.
  void sampleDone(Slot& s) {
    body::SourceMask all = 0;
    for (BodySource src : s.sources) all |= body::maskOf(src);
    if (!s.repeated && (s.pending & all) != all) return;
    s.pending = 0;
    s.repeated = false;
    if (running && model.fed() != 0) publish(model.updateFed(ex.now()));
  }

  // Every session's events, as they come: only the device's name is added.
  void forward(std::size_t i, const device::Event& e) {
    if (!eventHandler) return;
    device::Event out = e;
    out.device = adapters[i]->name();
    eventHandler(out);
  }

  void emitStale(std::size_t i, bool stale, Instant at, std::string text) {
    if (!eventHandler) return;
    device::Event e;
    e.device = adapters[i]->name();
    e.kind = stale ? device::EventKind::Stale : device::EventKind::Fresh;
    e.severity = stale ? device::Severity::Warning : device::Severity::Info;
    e.name = stale ? "stale" : "fresh";
    e.at = at;
    e.text = std::move(text);
    eventHandler(e);
  }

  // --- the update cycle (thesis 3.2.2 f) ---------------------------------------------

  [[nodiscard]] Duration staleAfter(std::size_t i) const {
    if (rig.staleAfter) return *rig.staleAfter;
    const double hz = adapters[i]->nominalRateHz();
    const Duration period = hz > 0 ? fromSeconds(1.0 / hz) : Duration::zero();
    const Duration cycle = onSampleMode() ? Duration::zero() : fromSeconds(1.0 / rig.modelUpdate.hz);
    return std::max<Duration>(3 * period + cycle, std::chrono::milliseconds(100));
  }

  [[nodiscard]] bool sourceFresh(BodySource s, Instant now) const {
    const auto k = static_cast<std::size_t>(s);
    const auto& last = lastFed[k];
    return last && sourceOwner[k] != kNone && now - *last <= staleAfter(sourceOwner[k]);
  }

  // A device is stale when one of the sources it feeds is (for the flock:
  // any bound bird); one that feeds none, when it has delivered nothing.
  [[nodiscard]] bool deviceStale(std::size_t i, Instant now) const {
    const Slot& s = slots[i];
    if (s.sources.empty()) return !s.lastSample || now - *s.lastSample > staleAfter(i);
    return std::any_of(s.sources.begin(), s.sources.end(),
                       [&](BodySource src) { return !sourceFresh(src, now); });
  }

  // The fixed cycle's tick.
  void update() { publish(model.update(ex.now())); }

  // On sample, when a source goes stale with nothing else published: a
  // frame that says so (the same values, the stale marks), now.
  void staleCheck() { publish(model.updateFed(ex.now())); }

  // On sample: the stale timer at the next instant a fresh source goes
  // stale (an event, nothing polls); nothing armed while none is fresh.
  void armStaleTimer(Instant now) {
    std::optional<Instant> next;
    for (std::size_t k = 0; k < kBodySourceCount; ++k) {
      if (!lastFed[k] || sourceOwner[k] == kNone) continue;
      const Instant at = *lastFed[k] + staleAfter(sourceOwner[k]) + Duration{1};
      if (at > now && (!next || at < *next)) next = at;
    }
    for (std::size_t i = 0; i < slots.size(); ++i) {
      if (!slots[i].sources.empty() || !slots[i].lastSample) continue;
      const Instant at = *slots[i].lastSample + staleAfter(i) + Duration{1};
      if (at > now && (!next || at < *next)) next = at;
    }
    if (!next) {
      staleTimer.cancel();
    } else if (!staleTimer.armed() || *staleTimer.deadline() != *next) {
      staleTimer.armAt(*next, [this] { staleCheck(); });
    }
  }

  // Marks the stale parts of a new frame, reports devices going stale or
  // fresh, and publishes it.
  void publish(const body::BodyFrame& updated) {
    const Instant now = ex.now();
    body::BodyFrame frame = updated;
    body::PartMask stale = 0;
    for (std::size_t p = 0; p < body::kPartCount; ++p) {
      const auto part = static_cast<body::Part>(p);
      const auto sources = partSources(part);
      const bool fresh = std::all_of(sources.begin(), sources.end(),
                                     [&](BodySource s) { return sourceFresh(s, now); });
      if (!fresh) stale |= body::maskOf(part);
    }
    frame.stale = stale;
    for (std::size_t i = 0; i < slots.size(); ++i) {
      Slot& s = slots[i];
      if (!s.session) continue;
      const bool isStale = deviceStale(i, now);
      if (isStale == s.stale) continue;
      s.stale = isStale;
      if (isStale) {
        const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(staleAfter(i));
        emitStale(i, true, now,
                  "no data for " + std::to_string(ms.count()) + " ms: its parts are marked stale");
      } else {
        emitStale(i, false, now, "data flowing: its parts are fresh");
      }
    }
    if (onSampleMode()) armStaleTimer(now);
    hub.publish(frame);
    if (frameHandler) frameHandler(frame);
  }

  [[nodiscard]] DeviceStatus statusOf(std::size_t i) const {
    const Slot& s = slots[i];
    DeviceStatus st;
    st.name = adapters[i]->name();
    st.rateHz = s.rate.hz(ex.now()) / std::max(1, adapters[i]->units());
    st.stale = deviceStale(i, ex.now());
    if (s.session) {
      st.state = std::string(s.session->stateText());
      st.deviceState = s.session->state();
      st.counters = s.session->counters();
    }
    return st;
  }

  [[nodiscard]] std::size_t indexOf(std::string_view name) const {
    for (std::size_t i = 0; i < adapters.size(); ++i) {
      if (adapters[i]->name() == name) return i;
    }
    return kNone;
  }

  Executor& ex;
  RigFile rig;
  body::BodyModel model;
  bms::FrameHub hub;
  std::vector<std::unique_ptr<DeviceAdapter>> adapters;
  std::vector<Slot> slots;
  PeriodicTimer updateTimer;  ///< the fixed cycle
  Timer staleTimer;           ///< on sample
  std::map<int, BodySource> unitSite;  ///< the bird bound at each FBB address
  std::array<std::optional<Instant>, kBodySourceCount> lastFed{};
  std::array<std::size_t, kBodySourceCount> sourceOwner{};  ///< the device feeding each source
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
  for (std::size_t i = 0; i < m.slots.size(); ++i) {
    const std::string& name = m.adapters[i]->name();
    if (!m.slots[i].session) {
      if (result) result = {Errc::InvalidArgument, name + ": no host link for every port"};
      continue;
    }
    if (Status s = m.slots[i].session->start(); !s && result)
      result = Status(s.code(), name + ": " + s.reason());
  }
  m.running = true;
  if (!m.onSampleMode()) {
    const double hz = m.rig.modelUpdate.hz;
    m.updateTimer.startHz(m.ex.now() + fromSeconds(1.0 / hz), hz,
                          [&m](std::int64_t, Instant) { m.update(); });
  }
  return result;
}

void DeviceLayer::stop() {
  Impl& m = *impl_;
  if (!m.running) return;
  m.running = false;
  m.updateTimer.stop();
  m.staleTimer.cancel();
  for (auto& s : m.slots) {
    if (s.session) (void)s.session->stop();
  }
}

Status DeviceLayer::restart(std::string_view name) {
  const std::size_t i = impl_->indexOf(name);
  if (i == kNone || !impl_->slots[i].session) {
    return {Errc::InvalidArgument, "no device '" + std::string(name) + "' in this rig"};
  }
  if (!impl_->running) return Status::ok();  // start() will
  return impl_->slots[i].session->start();
}

bool DeviceLayer::running() const { return impl_->running; }
bms::FrameHub& DeviceLayer::frames() { return impl_->hub; }
const body::BodyModel& DeviceLayer::model() const { return impl_->model; }
body::BodyModel& DeviceLayer::model() { return impl_->model; }

bool DeviceLayer::streaming() {
  if (!frames().latest()) return false;
  for (const auto& st : status())
    if (st.stale) return false;
  return true;
}

std::vector<DeviceStatus> DeviceLayer::status() const {
  std::vector<DeviceStatus> out;
  for (std::size_t i = 0; i < impl_->slots.size(); ++i) {
    if (impl_->slots[i].session) out.push_back(impl_->statusOf(i));
  }
  return out;
}

DeviceStatus DeviceLayer::status(std::string_view name) const {
  const std::size_t i = impl_->indexOf(name);
  if (i == kNone) {
    DeviceStatus st;
    st.name = std::string(name);
    return st;
  }
  return impl_->statusOf(i);
}

std::vector<std::string> DeviceLayer::devices() const {
  std::vector<std::string> out;
  for (std::size_t i = 0; i < impl_->slots.size(); ++i) {
    if (impl_->slots[i].session) out.push_back(impl_->adapters[i]->name());
  }
  return out;
}

const DeviceAdapter* DeviceLayer::adapter(std::string_view name) const {
  const std::size_t i = impl_->indexOf(name);
  return i == kNone ? nullptr : impl_->adapters[i].get();
}

const std::vector<std::unique_ptr<DeviceAdapter>>& DeviceLayer::adapters() const {
  return impl_->adapters;
}

Duration DeviceLayer::staleAfter(std::string_view name) const {
  const std::size_t i = impl_->indexOf(name);
  return i == kNone ? Duration::zero() : impl_->staleAfter(i);
}

void DeviceLayer::onSample(SampleHandler handler) { impl_->sampleHandler = std::move(handler); }
void DeviceLayer::onDeviceEvent(EventHandler handler) { impl_->eventHandler = std::move(handler); }
void DeviceLayer::onFrame(FrameHandler handler) { impl_->frameHandler = std::move(handler); }
void DeviceLayer::onBodyInput(InputHandler handler) { impl_->inputHandler = std::move(handler); }

}  // namespace director::rig

// SPDX-License-Identifier: MIT
/// @file
/// @brief The Flock of Birds adapter: the rig file's `flock:` section as a
///        driver session feeding the body model's birds, and as an emulated
///        flock reading the scripted subject through the forward model.
#include "rig/devices/flock.hpp"

#include <algorithm>

#include "drivers/flock_of_birds/session.hpp"
#include "emulators/flock_of_birds/faults.hpp"

namespace director::rig {
namespace {

fob::Hemisphere flockHemisphere(body::Hemisphere h) {
  switch (h) {
    case body::Hemisphere::Forward: return fob::Hemisphere::Forward;
    case body::Hemisphere::Aft: return fob::Hemisphere::Aft;
    case body::Hemisphere::Upper: return fob::Hemisphere::Upper;
    case body::Hemisphere::Lower: return fob::Hemisphere::Lower;
    case body::Hemisphere::Left: return fob::Hemisphere::Left;
    case body::Hemisphere::Right: return fob::Hemisphere::Right;
  }
  return fob::Hemisphere::Forward;
}

// Driver samples → the body model's birds (core/body/inputs.hpp).
void feedBird(const fob::Sample& s, BodyFeed& feed) {
  const auto rotation = s.rotation();
  if (s.positionIn && rotation) {
    body::BirdSample b;
    const auto& p = *s.positionIn;
    b.position = body::Vec3(p[0], p[1], p[2]);
    b.unit = body::LengthUnit::Inch;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) b.R_X_S(r, c) = (*rotation)[static_cast<std::size_t>(r * 3 + c)];
    }
    b.measuredAt = s.timing.measured.value_or(s.timing.firstByte);
    b.arrivedAt = s.timing.lastByte;
    feed.bird(s.address, b);
  }
  feed.seen(s.address, s.sequence, s.timing);
}

class EmulatedFlock final : public EmulatedDevice {
 public:
  EmulatedFlock(Executor& executor, const fob::emu::FlockConfig& config,
                std::span<link::DeviceEnd* const> ends, const motion::ScriptedSubject& subject)
      : source_(subject), device_(executor, config, source_) {
    status_ = attachPorts(device_, ends);
  }
  [[nodiscard]] Status status() const override { return status_; }
  [[nodiscard]] std::uint64_t recordsSent() const override {
    return device_.counters().recordsSent;
  }
  Status inject(const device::Fault& fault) override { return device_.inject(fault); }

 private:
  SubjectBirdSource source_;
  fob::emu::FlockDevice device_;
  Status status_;
};

class FlockAdapter final : public DeviceAdapter {
 public:
  explicit FlockAdapter(const RigFile& rig)
      : DeviceAdapter("flock"),
        spec_(*rig.flock),
        body_(rig.body),
        watchdog_(rig.watchdog),
        links_(rig.links()) {}

  [[nodiscard]] std::string_view kind() const override { return "flock"; }
  [[nodiscard]] std::vector<LinkPlan> links() const override {
    std::vector<LinkPlan> out;
    for (std::size_t i = 0; i < spec_.links.size(); ++i)
      out.push_back({links_[i].first, spec_.links[i], flockLine(spec_)});
    return out;
  }
  [[nodiscard]] double nominalRateHz() const override {
    return spec_.measurementRateHz / std::max(1, spec_.reportRate);
  }
  [[nodiscard]] int units() const override { return spec_.birds; }
  [[nodiscard]] std::vector<BodySource> sources() const override {
    std::vector<BodySource> out;
    for (const body::BirdBinding& b : body_.birds) out.push_back(siteSource(b.site));
    return out;
  }
  [[nodiscard]] body::PartMask parts() const override {
    return body::kMaskLA | body::kMaskRA | body::kMaskHED | body::kMaskTOR;
  }
  [[nodiscard]] std::string budgetLabel() const override {
    return spec_.links.size() == 1 ? "flock" : "flock (per-bird ports)";
  }
  // One bird per port with a port per bird: the budget is per port.
  [[nodiscard]] int unitsPerLink() const override {
    return spec_.links.size() == 1 ? spec_.birds : 1;
  }
  [[nodiscard]] int baud() const override { return spec_.baud; }
  [[nodiscard]] double specRecordBytes() const override {
    fob::RecordShape shape;
    shape.format = spec_.format;
    shape.groupAddress = spec_.links.size() == 1 && spec_.birds > 1;
    return static_cast<double>(shape.length());
  }

  [[nodiscard]] std::unique_ptr<device::Session> openSession(
      Executor& executor, std::span<link::HostEnd* const> ends, BodyFeed& feed) const override {
    if (ends.empty() || std::find(ends.begin(), ends.end(), nullptr) != ends.end())
      return nullptr;
    fob::SessionConfig c;
    c.configuration = ends.size() > 1 ? fob::Configuration::FlockPortPerBird
                                      : fob::Configuration::FlockOnePort;
    c.birds = spec_.birds;
    c.erc = spec_.erc;
    c.format = spec_.format;
    c.hemisphere = flockHemisphere(body_.transmitter.hemisphere);
    c.mode = fob::DataMode::Stream;
    c.reportRate = spec_.reportRate;
    c.measurementRateHz = spec_.measurementRateHz;
    // §5.1: the rig's full scale; an ERC is always 144 in.
    c.positionScale72 = !spec_.erc && body_.transmitter.fullScaleInch == 72.0;
    c.line = flockLine(spec_);
    if (watchdog_) c.watchdogTimeout = *watchdog_;
    auto session = std::make_unique<fob::Session>(
        executor, std::vector<link::HostEnd*>(ends.begin(), ends.end()), c);
    session->onSample([&feed](const fob::Sample& s) { feedBird(s, feed); });
    return session;
  }

  [[nodiscard]] std::unique_ptr<EmulatedDevice> emulate(
      Executor& executor, std::span<link::DeviceEnd* const> ends,
      const motion::ScriptedSubject& subject, std::uint64_t seed) const override {
    return std::make_unique<EmulatedFlock>(executor, flockConfig(spec_, seed), ends, subject);
  }
  [[nodiscard]] std::vector<std::string_view> faultKinds() const override {
    return fob::emu::supportedFaults();
  }
  [[nodiscard]] std::span<const device::FaultKindInfo> ownFaultKinds() const override {
    return fob::emu::faultKinds();
  }

 private:
  FlockSpec spec_;
  body::Rig body_;
  std::optional<Duration> watchdog_;
  std::vector<std::pair<std::string, std::string>> links_;
};

}  // namespace

link::LineSettings flockLine(const FlockSpec& spec) {
  return link::serial8N1(static_cast<std::uint32_t>(spec.baud));
}

fob::emu::FlockConfig flockConfig(const FlockSpec& spec, std::uint64_t seed) {
  using fob::emu::FlockConfig;
  using fob::emu::PortLayout;
  FlockConfig c = FlockConfig::flock(spec.birds, spec.erc, static_cast<std::uint32_t>(spec.baud),
                                     spec.links.size() > 1 ? PortLayout::PortPerBird
                                                           : PortLayout::OnePort);
  c.powerUpRateCount = fob::measurementCountFor(spec.measurementRateHz, c.crystalMHz);
  c.seed = seed;
  return c;
}

std::vector<int> portAddresses(const fob::emu::FlockConfig& config) {
  std::vector<int> out;
  if (config.ports == fob::emu::PortLayout::PortPerBird) {
    for (const auto& u : config.units) out.push_back(u.address);
  } else if (!config.units.empty()) {
    out.push_back(config.units.front().address);
  }
  return out;
}

Status attachPorts(fob::emu::FlockDevice& device, std::span<link::DeviceEnd* const> ends) {
  const std::vector<int> addresses = portAddresses(device.config());
  Status first;
  for (std::size_t i = 0; i < ends.size() && i < addresses.size(); ++i) {
    if (!ends[i]) continue;
    const Status s = device.config().ports == fob::emu::PortLayout::OnePort
                         ? device.attach(*ends[i])
                         : device.attach(addresses[i], *ends[i]);
    if (!s && first) first = s;
  }
  return first;
}

body::Rig bindBirdsInAddressOrder(body::Rig rig, const fob::emu::FlockConfig& config) {
  std::vector<body::BirdBinding> bound;
  std::size_t next = 0;
  for (const auto& u : config.units) {
    if (u.kind != fob::emu::UnitKind::Bird || !u.sensor || next >= rig.birds.size()) continue;
    body::BirdBinding b = rig.birds[next++];
    b.unit = u.address;
    bound.push_back(b);
  }
  rig.birds = bound;
  return rig;
}

fob::emu::BirdReading SubjectBirdSource::read(int fbbAddress, Instant t) {
  fob::emu::BirdReading r;
  const auto s = subject_->bird(fbbAddress, t);
  if (!s) {
    // A bird the rig does not bind (a spare unit): lying still 30 in out
    // along the transmitter's -X, where the subject stands (AFT).
    r.positionIn = {-30.0, 0.0, 0.0};
    return r;
  }
  const body::Vec3 p = s->positionInch();
  r.positionIn = {p.x(), p.y(), p.z()};
  for (int row = 0; row < 3; ++row) {
    for (int col = 0; col < 3; ++col)
      r.orientation[static_cast<std::size_t>(row * 3 + col)] = s->R_X_S(row, col);
  }
  return r;
}

std::vector<std::unique_ptr<DeviceAdapter>> flockAdapters(const RigFile& rig) {
  std::vector<std::unique_ptr<DeviceAdapter>> out;
  if (rig.flock) out.push_back(std::make_unique<FlockAdapter>(rig));
  return out;
}

}  // namespace director::rig

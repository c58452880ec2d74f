// SPDX-License-Identifier: MIT
/// @file
/// @brief The CyberGlove adapter: a rig file's `gloves:` entry as a driver
///        session feeding one of the body model's hands, and as an emulated
///        CGIU reading the scripted subject through the forward model.
#include "rig/devices/glove.hpp"

#include "drivers/cyberglove/protocol.hpp"
#include "drivers/cyberglove/session.hpp"
#include "emulators/cyberglove/faults.hpp"

namespace director::rig {
namespace {

// Driver samples → the body model's glove input. A record that says the
// glove is unplugged carries no angles: its hand goes stale.
void feedGlove(body::Side side, const glove::Sample& s, BodyFeed& feed) {
  if (s.plugged()) {
    body::GloveSample g;
    g.count = s.count;
    for (std::size_t k = 0; k < s.count && k < g.raw.size(); ++k) g.raw[k] = s.raw[k];
    g.measuredAt = s.timing.measured.value_or(s.timing.firstByte);
    g.arrivedAt = s.timing.lastByte;
    feed.glove(side, g);
  }
  feed.seen(0, s.sequence, s.timing);
}

class EmulatedGlove final : public EmulatedDevice {
 public:
  EmulatedGlove(Executor& executor, link::DeviceEnd& end, const motion::ScriptedSubject& subject,
                body::Side side, const glove::DeviceConfig& config)
      : source_(subject, side), device_(executor, end, source_, config) {}
  [[nodiscard]] Status status() const override { return Status::ok(); }
  [[nodiscard]] std::uint64_t recordsSent() const override { return device_.counters().records; }
  Status inject(const device::Fault& fault) override { return device_.inject(fault); }

 private:
  SubjectGloveSource source_;
  glove::GloveDevice device_;
};

class GloveAdapter final : public DeviceAdapter {
 public:
  GloveAdapter(const GloveSpec& spec, std::optional<Duration> watchdog)
      : DeviceAdapter(gloveName(spec.side)), spec_(spec), watchdog_(watchdog) {}

  [[nodiscard]] std::string_view kind() const override { return "glove"; }
  [[nodiscard]] std::vector<LinkPlan> links() const override {
    return {{name(), spec_.link, gloveLine(spec_)}};
  }
  [[nodiscard]] double nominalRateHz() const override { return spec_.rateHz; }
  [[nodiscard]] std::vector<BodySource> sources() const override {
    return {gloveSource(spec_.side)};
  }
  [[nodiscard]] body::PartMask parts() const override {
    return spec_.side == body::Side::Left ? body::kMaskLH : body::kMaskRH;
  }
  [[nodiscard]] int baud() const override { return spec_.baud; }

  [[nodiscard]] std::unique_ptr<device::Session> openSession(
      Executor& executor, std::span<link::HostEnd* const> ends, BodyFeed& feed) const override {
    if (ends.size() != 1 || !ends[0]) return nullptr;
    glove::SessionConfig c;
    c.name = name();
    c.expectedHand = spec_.side == body::Side::Left ? glove::Hand::Left : glove::Hand::Right;
    c.line = gloveLine(spec_);
    c.mode = glove::SessionMode::Stream;
    c.rateHz = spec_.rateHz;
    if (watchdog_) c.watchdog = *watchdog_;
    auto session = std::make_unique<glove::Session>(executor, *ends[0], c);
    session->onSample(
        [&feed, side = spec_.side](const glove::Sample& s) { feedGlove(side, s, feed); });
    return session;
  }

  [[nodiscard]] std::unique_ptr<EmulatedDevice> emulate(
      Executor& executor, std::span<link::DeviceEnd* const> ends,
      const motion::ScriptedSubject& subject, std::uint64_t seed) const override {
    if (ends.size() != 1 || !ends[0]) return nullptr;
    // Seeds as the rig has always given them: the left glove seed + 1, the right seed + 2.
    const std::uint64_t own = seed + 1 + static_cast<std::uint64_t>(spec_.side);
    return std::make_unique<EmulatedGlove>(executor, *ends[0], subject, spec_.side,
                                           gloveConfig(spec_, own));
  }
  [[nodiscard]] std::vector<std::string_view> faultKinds() const override {
    return glove::supportedFaults();
  }
  [[nodiscard]] std::span<const device::FaultKindInfo> ownFaultKinds() const override {
    return glove::faultKinds();
  }

 private:
  GloveSpec spec_;
  std::optional<Duration> watchdog_;
};

}  // namespace

std::string gloveName(body::Side side) { return "glove-" + std::string(body::sideName(side)); }

link::LineSettings gloveLine(const GloveSpec& spec) {
  return link::serial8N1(static_cast<std::uint32_t>(spec.baud));
}

glove::DeviceConfig gloveConfig(const GloveSpec& spec, std::uint64_t seed) {
  glove::DeviceConfig c;
  c.sensors = static_cast<std::uint8_t>(spec.sensors);
  c.hand = spec.side == body::Side::Left ? glove::Hand::Left : glove::Hand::Right;
  c.baud = static_cast<std::uint32_t>(spec.baud);
  c.seed = seed;
  return c;
}

glove::SensorFrame SubjectGloveSource::read(Instant t) {
  glove::SensorFrame f;
  f.raw.fill(128);
  const auto s = subject_->glove(side_, t);
  if (!s) return f;
  // §5: record order is the ascending bits of the glove's hardware mask.
  const auto mask = glove::hardwareMaskFor(s->count);
  if (!mask) return f;
  std::array<glove::Sensor, glove::kMaskBits> order{};
  const std::size_t n = glove::recordOrder(*mask, s->count, order);
  for (std::size_t k = 0; k < n; ++k) f.raw[static_cast<std::size_t>(order[k])] = s->raw[k];
  return f;
}

std::vector<std::unique_ptr<DeviceAdapter>> gloveAdapters(const RigFile& rig) {
  // Left before right, whatever the file's order.
  std::vector<std::unique_ptr<DeviceAdapter>> out;
  for (body::Side side : {body::Side::Left, body::Side::Right}) {
    if (const GloveSpec* g = rig.glove(side))
      out.push_back(std::make_unique<GloveAdapter>(*g, rig.watchdog));
  }
  return out;
}

}  // namespace director::rig

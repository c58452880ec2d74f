// SPDX-License-Identifier: MIT
#include "rig/emulated_rig.hpp"

namespace director::rig {

link::LineSettings flockLine(const FlockSpec& spec) {
  return link::serial8N1(static_cast<std::uint32_t>(spec.baud));
}
link::LineSettings gloveLine(const GloveSpec& spec) {
  return link::serial8N1(static_cast<std::uint32_t>(spec.baud));
}
link::LineSettings eyeLine(const EyeSpec& spec) {
  return link::serial8N1(static_cast<std::uint32_t>(spec.effectiveBaud()));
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

glove::DeviceConfig gloveConfig(const GloveSpec& spec, std::uint64_t seed) {
  glove::DeviceConfig c;
  c.sensors = static_cast<std::uint8_t>(spec.sensors);
  c.hand = spec.side == body::Side::Left ? glove::Hand::Left : glove::Hand::Right;
  c.baud = static_cast<std::uint32_t>(spec.baud);
  c.seed = seed;
  return c;
}

eye::EyeDeviceConfig eyeConfig(const EyeSpec& spec, std::uint64_t seed) {
  eye::EyeDeviceConfig c;
  c.protocol = spec.protocol;
  c.rateHz = spec.rateHz;
  c.line = eyeLine(spec);
  c.seed = seed;
  return c;
}

EmulatedRig::EmulatedRig(Executor& executor, const RigFile& rig,
                         const motion::ScriptedSubject& subject, DeviceLinks links,
                         std::uint64_t seed)
    : birdSource_(subject), eyeSource_(subject) {
  auto note = [&](Status s) {
    if (!s && status_) status_ = std::move(s);
  };
  if (rig.flock && !links.flock.empty()) {
    const fob::emu::FlockConfig config = flockConfig(*rig.flock, seed);
    flock_ = std::make_unique<fob::emu::FlockDevice>(executor, config, birdSource_);
    if (links.flock.size() == 1) {
      if (links.flock.front()) note(flock_->attach(*links.flock.front()));
    } else {
      for (std::size_t i = 0; i < links.flock.size() && i < config.units.size(); ++i) {
        if (links.flock[i]) note(flock_->attach(config.units[i].address, *links.flock[i]));
      }
    }
  }
  for (const GloveSpec& g : rig.gloves) {
    const auto i = static_cast<std::size_t>(g.side);
    if (!links.glove[i]) continue;
    gloveSources_[i] = std::make_unique<SubjectGloveSource>(subject, g.side);
    gloves_[i] = std::make_unique<glove::GloveDevice>(executor, *links.glove[i], *gloveSources_[i],
                                                      gloveConfig(g, seed + 1 + i));
  }
  if (rig.eye && links.eye) {
    const eye::EyeDeviceConfig config = eyeConfig(*rig.eye, seed + 3);
    if (Status s = eye::EyeDevice::validate(config); !s) {
      note(Status(s.code(), "eye emulator: " + s.reason()));
    } else {
      eye_ = std::make_unique<eye::EyeDevice>(executor, *links.eye, eyeSource_, config);
      note(eye_->powerOn());
    }
  }
}

EmulatedRig::~EmulatedRig() = default;

std::uint64_t EmulatedRig::flockRecordsSent() const {
  return flock_ ? flock_->counters().recordsSent : 0;
}
std::uint64_t EmulatedRig::flockRecordsSent(int fbbAddress) const {
  return flock_ ? flock_->recordsSent(fbbAddress) : 0;
}
std::uint64_t EmulatedRig::gloveRecordsSent(body::Side side) const {
  const auto& g = gloves_[static_cast<std::size_t>(side)];
  return g ? g->counters().records : 0;
}
std::uint64_t EmulatedRig::eyeRecordsSent() const { return eye_ ? eye_->counters().recordsSent : 0; }

}  // namespace director::rig

// SPDX-License-Identifier: MIT
/// @file
/// @brief The eye-tracker adapter: the rig file's `eye:` section as a driver
///        session feeding the body model's eye, and as an emulated tracker
///        reading the scripted subject through the forward model.
#include "rig/devices/eye.hpp"

#include "drivers/eyetracker/session.hpp"
#include "emulators/eyetracker/faults.hpp"

namespace director::rig {
namespace {

// Driver samples → the body model's eye input. A blink is data (the eye
// is shut), not silence: the part stays fresh.
void feedEye(const eye::EyeSample& s, BodyFeed& feed) {
  body::EyeSample e;
  e.measuredAt = s.timing.measured.value_or(s.timing.firstByte);
  e.arrivedAt = s.timing.lastByte;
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
  feed.eye(e);
  feed.seen(0, s.index, s.timing);
}

class EmulatedEye final : public EmulatedDevice {
 public:
  EmulatedEye(Executor& executor, link::DeviceEnd& end, const motion::ScriptedSubject& subject,
              const eye::EyeDeviceConfig& config)
      : source_(subject) {
    if (Status s = eye::EyeDevice::validate(config); !s) {
      status_ = Status(s.code(), "eye emulator: " + s.reason());
      return;
    }
    device_ = std::make_unique<eye::EyeDevice>(executor, end, source_, config);
    status_ = device_->powerOn();
  }
  [[nodiscard]] Status status() const override { return status_; }
  [[nodiscard]] std::uint64_t recordsSent() const override {
    return device_ ? device_->counters().recordsSent : 0;
  }
  Status inject(const device::Fault& fault) override {
    if (!device_) return status_;
    return device_->inject(fault);
  }

 private:
  SubjectEyeSource source_;
  std::unique_ptr<eye::EyeDevice> device_;
  Status status_;
};

class EyeAdapter final : public DeviceAdapter {
 public:
  EyeAdapter(const EyeSpec& spec, std::optional<Duration> watchdog)
      : DeviceAdapter("eye"), spec_(spec), watchdog_(watchdog) {}

  [[nodiscard]] std::string_view kind() const override { return "eye"; }
  [[nodiscard]] std::vector<LinkPlan> links() const override {
    return {{name(), spec_.link, eyeLine(spec_)}};
  }
  [[nodiscard]] double nominalRateHz() const override { return spec_.rateHz; }
  [[nodiscard]] std::vector<BodySource> sources() const override { return {BodySource::Eye}; }
  [[nodiscard]] body::PartMask parts() const override { return body::kMaskEYE; }
  [[nodiscard]] int baud() const override { return spec_.effectiveBaud(); }

  [[nodiscard]] std::unique_ptr<device::Session> openSession(
      Executor& executor, std::span<link::HostEnd* const> ends, BodyFeed& feed) const override {
    if (ends.size() != 1 || !ends[0]) return nullptr;
    eye::SessionConfig c;
    c.protocol = spec_.protocol;
    c.line = eyeLine(spec_);
    c.rateHz = spec_.rateHz;
    if (watchdog_) c.watchdogTimeout = *watchdog_;
    auto session = std::make_unique<eye::Session>(executor, *ends[0], c);
    session->onSample([&feed](const eye::EyeSample& s) { feedEye(s, feed); });
    return session;
  }

  [[nodiscard]] std::unique_ptr<EmulatedDevice> emulate(
      Executor& executor, std::span<link::DeviceEnd* const> ends,
      const motion::ScriptedSubject& subject, std::uint64_t seed) const override {
    if (ends.size() != 1 || !ends[0]) return nullptr;
    // The seed as the rig has always given it: the rig's + 3.
    return std::make_unique<EmulatedEye>(executor, *ends[0], subject, eyeConfig(spec_, seed + 3));
  }
  [[nodiscard]] std::vector<std::string_view> faultKinds() const override {
    return eye::supportedFaults();
  }
  [[nodiscard]] std::span<const device::FaultKindInfo> ownFaultKinds() const override {
    return eye::faultKinds();
  }

 private:
  EyeSpec spec_;
  std::optional<Duration> watchdog_;
};

}  // namespace

link::LineSettings eyeLine(const EyeSpec& spec) {
  return link::serial8N1(static_cast<std::uint32_t>(spec.effectiveBaud()));
}

eye::EyeDeviceConfig eyeConfig(const EyeSpec& spec, std::uint64_t seed) {
  eye::EyeDeviceConfig c;
  c.protocol = spec.protocol;
  c.rateHz = spec.rateHz;
  c.line = eyeLine(spec);
  c.seed = seed;
  return c;
}

eye::EyeReading SubjectEyeSource::readingAt(Instant t) {
  eye::EyeReading r;
  const auto s = subject_->eye(t);
  if (!s) {
    r.tracking = false;
    return r;
  }
  r.pupilH = s->pupilH;
  r.pupilV = s->pupilV;
  r.crH = s->crH;
  r.crV = s->crV;
  r.pupilDiameter = 40.0;  // not modelled; only sent when the layout has the channel
  r.tracking = s->tracking;
  return r;
}

std::vector<std::unique_ptr<DeviceAdapter>> eyeAdapters(const RigFile& rig) {
  std::vector<std::unique_ptr<DeviceAdapter>> out;
  if (rig.eye) out.push_back(std::make_unique<EyeAdapter>(*rig.eye, rig.watchdog));
  return out;
}

}  // namespace director::rig

// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements calibration_session.hpp: a calibration procedure run step by step with a
///        person on a rig, each hold checked for stillness and repeated when it moved.
#include "rig/calibration_session.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "core/body/text.hpp"

namespace director::rig {
namespace {

using namespace std::chrono_literals;
using Phase = CalibrationSession::Progress::Phase;

constexpr double kGloveSpreadLimit = 3.0;  // counts
constexpr double kBodySpreadLimit = 1.0;   // cm
constexpr Duration kProgressEvery = 50ms;

// Mean and standard deviation of values added one by one.
struct Running {
  std::size_t n = 0;
  double sum = 0.0;
  double sumSq = 0.0;
  void add(double v) {
    ++n;
    sum += v;
    sumSq += v * v;
  }
  [[nodiscard]] double sd() const {
    if (n < 2) return 0.0;
    const double mean = sum / static_cast<double>(n);
    return std::sqrt(std::max(0.0, sumSq / static_cast<double>(n) - mean * mean));
  }
};

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

Instant& measuredAt(std::variant<body::BirdSample, body::GloveSample, body::EyeSample>& s) {
  return std::visit([](auto& x) -> Instant& { return x.measuredAt; }, s);
}

}  // namespace

std::string_view procedureName(Procedure p) {
  switch (p) {
    case Procedure::Gloves:
      return "glove";
    case Procedure::Body:
      return "body";
    case Procedure::Eye:
      return "eye";
  }
  return "glove";
}

std::optional<Procedure> parseProcedure(std::string_view name) {
  if (name == "glove" || name == "gloves") return Procedure::Gloves;
  if (name == "body") return Procedure::Body;
  if (name == "eye") return Procedure::Eye;
  return std::nullopt;
}

body::CalibrationPlan planOf(Procedure p) {
  switch (p) {
    case Procedure::Gloves:
      return body::gloveCalibrationPlan();
    case Procedure::Body:
      return body::bodyCalibrationPlan();
    case Procedure::Eye:
      return body::eyeCalibrationPlan();
  }
  return body::gloveCalibrationPlan();
}

struct CalibrationSession::Held {
  using Input = HeldInput;
  std::vector<Input> inputs;
  std::map<std::pair<std::string, std::size_t>, Running> gloveSensors;  // (device, sensor)
  std::map<std::pair<int, int>, Running> birdAxes;                       // (unit, axis)
  std::vector<double> eyeH, eyeV;
};

CalibrationSession::CalibrationSession(Executor& executor, Procedure procedure, const RigFile& rig,
                                       body::SubjectCalibration base, bool waitForReady)
    : executor_(executor),
      procedure_(procedure),
      rig_(rig),
      base_(std::move(base)),
      plan_(planOf(procedure)),
      waitForReady_(waitForReady),
      attempts_(plan_.steps.size(), 0),
      held_(std::make_unique<Held>()),
      transition_(executor),
      ticker_(executor),
      result_(base_) {}

CalibrationSession::~CalibrationSession() = default;

void CalibrationSession::start() {
  timelineStart_ = executor_.now();
  beginStep(0);
}

void CalibrationSession::beginStep(std::size_t step) {
  step_ = step;
  ++attempts_[step];
  *held_ = Held{};
  if (waitForReady_) {
    phase_ = Phase::WaitingForReady;
    phaseStart_ = executor_.now();
    report(Phase::WaitingForReady, 0.0);
    return;
  }
  beginSettle();
}

void CalibrationSession::ready() {
  if (phase_ == Phase::WaitingForReady && !finished_ && !plan_.steps.empty()) beginSettle();
}

void CalibrationSession::beginSettle() {
  phase_ = Phase::Settling;
  phaseStart_ = executor_.now();
  report(Phase::Settling, 0.0);
  transition_.armAt(phaseStart_ + plan_.steps[step_].settle, [this] { beginHold(); });
  ticker_.armAt(phaseStart_ + kProgressEvery, [this] { tick(); });
}

void CalibrationSession::beginHold() {
  phase_ = Phase::Holding;
  phaseStart_ = executor_.now();
  *held_ = Held{};
  report(Phase::Holding, 0.0);
  transition_.armAt(phaseStart_ + plan_.steps[step_].hold, [this] { endHold(); });
}

void CalibrationSession::tick() {
  if (phase_ != Phase::Settling && phase_ != Phase::Holding) return;
  const body::CalibrationStep& s = plan_.steps[step_];
  const Duration length = phase_ == Phase::Settling ? s.settle : s.hold;
  const double f = length > Duration::zero() ? toSeconds(executor_.now() - phaseStart_) /
                                                   toSeconds(length)
                                             : 1.0;
  report(phase_, std::clamp(f, 0.0, 1.0));
  ticker_.armAt(executor_.now() + kProgressEvery, [this] { tick(); });
}

void CalibrationSession::add(const BodyInput& input) {
  // The live value, whatever the phase.
  if (const auto* g = std::get_if<body::GloveSample>(&input.sample)) {
    double sum = 0.0;
    for (std::size_t i = 0; i < g->count; ++i) sum += g->raw[i];
    if (procedure_ == Procedure::Gloves && g->count > 0) live_ = sum / g->count;
  }
  if (const auto* e = std::get_if<body::EyeSample>(&input.sample)) {
    if (procedure_ == Procedure::Eye && e->tracking) live_ = e->pupilMinusCr().norm();
  }
  if (phase_ != Phase::Holding) return;
  Held& h = *held_;
  if (const auto* g = std::get_if<body::GloveSample>(&input.sample)) {
    if (procedure_ != Procedure::Gloves) return;
    const auto table = body::gloveSensors(g->count);
    for (std::size_t i = 0; i < g->count && i < table.size(); ++i) {
      if (table[i].kind == body::GloveSensorKind::Unmodelled) continue;
      h.gloveSensors[{std::string(input.device), i}].add(g->raw[i]);
    }
  } else if (const auto* b = std::get_if<body::BirdSample>(&input.sample)) {
    if (procedure_ != Procedure::Body) return;
    const body::Vec3 p = b->positionCm();
    for (int k = 0; k < 3; ++k) h.birdAxes[{input.unit, k}].add(p[k]);
    // The live value: the distance between the two cuff birds (the span the T-pose measures).
    std::optional<body::Vec3> cuffs[2];
    for (const body::BirdBinding& bb : rig_.body.birds) {
      const int side = bb.site == body::Site::LeftCuff ? 0 : bb.site == body::Site::RightCuff ? 1 : -1;
      if (side < 0) continue;
      const auto mx = h.birdAxes.find({bb.unit, 0});
      if (mx == h.birdAxes.end() || mx->second.n == 0) continue;
      const double n = static_cast<double>(mx->second.n);
      cuffs[side] = body::Vec3(mx->second.sum / n, h.birdAxes[{bb.unit, 1}].sum / n,
                               h.birdAxes[{bb.unit, 2}].sum / n);
    }
    if (cuffs[0] && cuffs[1]) live_ = (*cuffs[0] - *cuffs[1]).norm();
  } else if (const auto* e = std::get_if<body::EyeSample>(&input.sample)) {
    if (procedure_ != Procedure::Eye || !e->tracking) return;
    const body::Vec2 d = e->pupilMinusCr();
    h.eyeH.push_back(d.x());
    h.eyeV.push_back(d.y());
  } else {
    return;
  }
  h.inputs.push_back({std::string(input.device), input.unit, input.sample});
}

double CalibrationSession::spreadNow() const {
  const Held& h = *held_;
  double spread = 0.0;
  switch (procedure_) {
    case Procedure::Gloves:
      for (const auto& [key, r] : h.gloveSensors) spread = std::max(spread, r.sd());
      break;
    case Procedure::Body:
      for (const auto& [key, r] : h.birdAxes) spread = std::max(spread, r.sd());
      break;
    case Procedure::Eye: {
      for (const std::vector<double>* v : {&h.eyeH, &h.eyeV}) {
        const double m = median(*v);
        std::vector<double> dev;
        dev.reserve(v->size());
        for (double x : *v) dev.push_back(std::abs(x - m));
        spread = std::max(spread, median(dev));
      }
      break;
    }
  }
  return spread;
}

void CalibrationSession::endHold() {
  ticker_.cancel();
  const double spread = spreadNow();
  const double limit = procedure_ == Procedure::Gloves ? kGloveSpreadLimit
                       : procedure_ == Procedure::Body ? kBodySpreadLimit
                                                       : body::EyeCalibrator::kMaxSpreadPx;
  const bool enough = held_->inputs.size() >= kMinHoldSamples;
  if (!enough || spread > limit) {
    report(Phase::NotStill, 1.0);
    if (attempts_[step_] >= kMaxAttempts) {
      status_ = {Errc::Timeout,
                 body::text::printf("%s calibration: step %zu (%s) was not held still in %d attempts "
                              "(spread %.2f, at most %.2f; %zu samples)",
                              std::string(procedureName(procedure_)).c_str(), step_ + 1,
                              plan_.steps[step_].name.c_str(), kMaxAttempts, spread, limit,
                              held_->inputs.size())};
      finished_ = true;
      report(Phase::Finished, 1.0);
      return;
    }
    beginStep(step_);
    return;
  }
  // Onto the plan's timeline: this hold becomes the step's hold window.
  const body::CalibrationStep& s = plan_.steps[step_];
  const Instant windowStart = timelineStart_ + plan_.stepStart(step_) + s.settle;
  for (Held::Input& in : held_->inputs) {
    Instant& at = measuredAt(in.sample);
    at = windowStart + std::clamp(at - phaseStart_, Duration::zero(), s.hold - 1ns);
    accepted_.push_back(std::move(in));
  }
  report(Phase::Accepted, 1.0);
  if (step_ + 1 < plan_.steps.size()) {
    beginStep(step_ + 1);
  } else {
    finish();
  }
}

void CalibrationSession::finish() {
  result_ = base_;
  switch (procedure_) {
    case Procedure::Gloves: {
      std::vector<std::pair<std::string, body::GloveCalibrator>> calibrators;
      for (const body::GloveBinding& g : rig_.body.gloves) {
        calibrators.emplace_back("glove-" + std::string(body::sideName(g.side)),
                                 body::GloveCalibrator(g.side, g.sensors, timelineStart_));
      }
      for (const Held::Input& in : accepted_) {
        const auto* g = std::get_if<body::GloveSample>(&in.sample);
        for (auto& [device, c] : calibrators)
          if (g && device == in.device) c.add(*g);
      }
      status_ = calibrators.empty()
                    ? Status{Errc::InvalidArgument, "glove calibration: the rig has no gloves"}
                    : Status::ok();
      for (std::size_t i = 0; i < calibrators.size() && status_; ++i) {
        const body::Side side = rig_.body.gloves[i].side;
        status_ = calibrators[i].second.finish(base_.glove(side), &result_.glove(side));
      }
      break;
    }
    case Procedure::Body: {
      body::BodyCalibrator c(rig_.body, timelineStart_);
      for (const Held::Input& in : accepted_) {
        if (const auto* b = std::get_if<body::BirdSample>(&in.sample)) c.addBird(in.unit, *b);
      }
      status_ = c.finish(base_, &result_);
      break;
    }
    case Procedure::Eye: {
      body::EyeCalibrator c(timelineStart_);
      for (const Held::Input& in : accepted_) {
        if (const auto* e = std::get_if<body::EyeSample>(&in.sample)) c.add(*e);
      }
      status_ = c.finish(&result_.eye);
      break;
    }
  }
  if (!status_) result_ = base_;
  finished_ = true;
  report(Phase::Finished, 1.0);
}

void CalibrationSession::report(Progress::Phase phase, double fraction) {
  if (!progress_) return;
  Progress p;
  p.phase = phase;
  p.step = step_;
  p.steps = plan_.steps.size();
  if (step_ < plan_.steps.size()) {
    p.name = plan_.steps[step_].name;
    p.instruction = plan_.steps[step_].instruction;
    p.attempt = attempts_[step_];
  }
  p.fraction = fraction;
  p.liveLabel = procedure_ == Procedure::Gloves ? "mean raw count"
                : procedure_ == Procedure::Body ? "cuff-to-cuff cm"
                                                : "|P-CR| px";
  p.live = live_;
  p.spread = phase == Phase::Holding || phase == Phase::NotStill || phase == Phase::Accepted
                 ? spreadNow()
                 : 0.0;
  p.spreadLimit = procedure_ == Procedure::Gloves ? kGloveSpreadLimit
                  : procedure_ == Procedure::Body ? kBodySpreadLimit
                                                  : body::EyeCalibrator::kMaxSpreadPx;
  p.status = status_;
  progress_(p);
}

}  // namespace director::rig

// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements assertions.hpp: Judging a run.
#include "scenario/assertions.hpp"

#include <algorithm>
#include <cmath>

#include "core/body/text.hpp"

namespace director::scenario {
namespace {

namespace text = body::text;

bool selected(const std::string& want, const DeviceFigures& d) {
  return want == "all" || want == d.name || want == d.kind || want == d.link;
}

bool faultHits(const FaultRecord& f, const DeviceFigures& d) {
  return f.device == d.name || f.target == d.name || f.target == d.link;
}

CheckResult make(std::string name, const CheckSpec& spec) {
  CheckResult c;
  c.name = std::move(name);
  c.kind = std::string(checkKindName(spec.kind));
  return c;
}

std::vector<const DeviceFigures*> devicesFor(const CheckSpec& spec, const RunResult& r,
                                             CheckResult* missing) {
  std::vector<const DeviceFigures*> out;
  for (const auto& d : r.devices)
    if (selected(spec.device, d)) out.push_back(&d);
  if (out.empty()) {
    *missing = make(std::string(checkKindName(spec.kind)) + " " + spec.device, spec);
    missing->expected = "a device named " + spec.device;
    missing->actual = "none in the rig";
  }
  return out;
}

void rate(const CheckSpec& spec, RunResult& r) {
  CheckResult missing;
  const auto devices = devicesFor(spec, r, &missing);
  if (devices.empty()) r.checks.push_back(missing);
  for (const auto* d : devices) {
    CheckResult c = make("rate " + d->name, spec);
    c.expected = text::printf("%.2f Hz ± %.1f %%", d->nominalHz, spec.tolerance * 100.0);
    c.actual = text::printf("%.2f Hz", d->deliveredHz);
    c.pass = d->nominalHz > 0 &&
             std::abs(d->deliveredHz - d->nominalHz) <= spec.tolerance * d->nominalHz + 1e-9;
    if (!c.pass)
      c.reason = text::printf("off by %.2f %%", 100.0 * (d->deliveredHz / d->nominalHz - 1.0));
    r.checks.push_back(c);
  }
}

void loss(const Scenario& sc, const CheckSpec& spec, RunResult& r, const JudgeOptions& o) {
  CheckResult missing;
  const auto devices = devicesFor(spec, r, &missing);
  if (devices.empty()) r.checks.push_back(missing);
  for (const auto* d : devices) {
    CheckResult c = make("loss " + d->name, spec);
    if (!o.scriptedSubject || d->emitted == 0) {
      // A real device: only the driver's own sequence accounting is known.
      c.expected = "no records lost by sequence";
      c.actual = std::to_string(d->lost) + " lost";
      c.pass = d->lost == 0;
      r.checks.push_back(c);
      continue;
    }
    std::uint64_t mustCost = 0, canCost = 0;
    bool anyFault = false;
    for (std::size_t i = 0; i < r.faults.size() && i < sc.faults.size(); ++i) {
      if (!faultHits(r.faults[i], *d)) continue;
      anyFault = true;
      canCost += lossBound(sc.faults[i], d->recordBytes, d->nominalHz,
                           r.faults[i].recoverySeconds.value_or(sc.durationSeconds));
      const device::FaultKindInfo* info = sc.faults[i].kindInfo();
      if (info && info->mustCost) mustCost += 1;
    }
    // Emitted whole but not decoded; one record may still be on the line at the end.
    const std::uint64_t missingRecords = d->emitted > d->received ? d->emitted - d->received : 0;
    const std::uint64_t lost = missingRecords > 0 ? missingRecords - 1 : 0;
    if (!anyFault) {
      c.expected = "0 lost (emitted = received, ≤ 1 in flight at the end)";
      c.actual = std::to_string(d->emitted) + " emitted, " + std::to_string(d->received) +
                 " received, driver counted " + std::to_string(d->lost) + " lost";
      c.pass = lost == 0 && d->lost == 0 && d->received <= d->emitted;
    } else {
      c.expected = std::to_string(mustCost) + ".." + std::to_string(canCost) +
                   " records lost, as the faults explain";
      c.actual = std::to_string(missingRecords) + " not decoded (" + std::to_string(d->emitted) +
                 " emitted, " + std::to_string(d->received) + " received)";
      c.pass = missingRecords >= mustCost && lost <= canCost;
    }
    r.checks.push_back(c);
  }
  if (spec.device == "all" && r.bodyFrames > 0) {
    CheckResult c = make("loss client", spec);
    c.expected = "every body frame published reaches the client (the last may be on its way)";
    c.actual = std::to_string(r.clientFrames) + " of " + std::to_string(r.bodyFrames);
    c.pass = r.clientFrames <= r.bodyFrames && r.clientFrames + 1 >= r.bodyFrames;
    r.checks.push_back(c);
  }
}

void latency(const CheckSpec& spec, RunResult& r) {
  bool found = false;
  for (const auto& s : r.latency) {
    if (s.stage != spec.stage || (spec.device != "all" ? s.device != spec.device : s.device != "all"))
      continue;
    found = true;
    CheckResult c = make(
        "latency " + s.device + " " + s.stage + " p" + text::printf("%g", spec.percentile), spec);
    const double v = percentile(s.samplesMs, spec.percentile);
    c.expected = text::printf("p%g ≤ %g ms", spec.percentile, spec.maxMs);
    c.actual = text::printf("%.3f ms over ", v) + std::to_string(s.samplesMs.size()) + " samples";
    c.pass = !s.samplesMs.empty() && v <= spec.maxMs;
    if (s.samplesMs.empty()) c.reason = "no samples";
    r.checks.push_back(c);
  }
  if (!found) {
    CheckResult c = make("latency " + spec.device + " " + spec.stage, spec);
    c.expected = text::printf("p%g ≤ %g ms", spec.percentile, spec.maxMs);
    c.actual = "stage not measured";
    r.checks.push_back(c);
  }
}

void recovery(const CheckSpec& spec, RunResult& r) {
  std::size_t n = 0;
  for (const auto& f : r.faults) {
    if (spec.device != "all" && f.device != spec.device && f.target != spec.device) continue;
    ++n;
    CheckResult c = make("recovery after " + f.label, spec);
    c.expected = text::printf("samples again within %g s", spec.maxSeconds);
    c.actual = f.recoverySeconds ? text::printf("%.3f s", *f.recoverySeconds) : "never recovered";
    c.pass = f.recoverySeconds && *f.recoverySeconds <= spec.maxSeconds;
    r.checks.push_back(c);
  }
  if (n == 0) {
    CheckResult c = make("recovery " + spec.device, spec);
    c.expected = "at least one fault to recover from";
    c.actual = "no faults";
    r.checks.push_back(c);
  }
}

void angles(const CheckSpec& spec, RunResult& r, const JudgeOptions& o) {
  if (!o.scriptedSubject) {
    CheckResult c = make("angles", spec);
    c.skipped = true;
    c.reason = "needs a scripted subject";
    r.checks.push_back(c);
    return;
  }
  std::size_t n = 0;
  for (const auto& a : r.angles) {
    if (!spec.dofs.empty() && std::find(spec.dofs.begin(), spec.dofs.end(), a.dof) == spec.dofs.end())
      continue;
    ++n;
    CheckResult c = make("angles " + a.dof, spec);
    c.expected = text::printf("max |recovered − scripted| ≤ %g°", spec.maxErrorDeg);
    c.actual = text::printf("max %.3f°, rms %.3f°", a.maxErrorDeg, a.rmsErrorDeg);
    c.pass = a.recovered.points.size() > 0 && a.maxErrorDeg <= spec.maxErrorDeg;
    r.checks.push_back(c);
  }
  if (n == 0) {
    CheckResult c = make("angles", spec);
    c.expected = "angles compared";
    c.actual = "none measured";
    r.checks.push_back(c);
  }
}

void segmentCheck(const CheckSpec& spec, RunResult& r, const JudgeOptions& o) {
  CheckResult c = make("segment " + std::string(segment::jointPairName(spec.pair)) +
                           text::printf(" starting %g–%g s", spec.fromSeconds, spec.toSeconds),
                       spec);
  if (!o.scriptedSubject) {
    c.skipped = true;
    c.reason = "needs a scripted subject";
    r.checks.push_back(c);
    return;
  }
  c.expected = "a kept " + std::string(segment::jointPairName(spec.pair)) + " segment" +
               (spec.minLengthSeconds > 0 ? text::printf(" of ≥ %g s", spec.minLengthSeconds) : "");
  std::string seen;
  for (const auto& s : r.segments) {
    if (!s.kept) continue;
    seen += (seen.empty() ? "" : ", ") + s.pair + text::printf(" %.2f–%.2f s", s.start, s.end);
    if (s.pair == segment::jointPairName(spec.pair) && s.start >= spec.fromSeconds &&
        s.start <= spec.toSeconds && s.end - s.start >= spec.minLengthSeconds)
      c.pass = true;
  }
  c.actual = seen.empty() ? "no kept segments" : seen;
  r.checks.push_back(c);
}

void commandCheck(const CheckSpec& spec, RunResult& r, const JudgeOptions& o) {
  CheckResult c = make("command '" + spec.send + "'", spec);
  if (!o.scriptedSubject) {
    c.skipped = true;
    c.reason = "needs a scripted subject";
    r.checks.push_back(c);
    return;
  }
  c.expected = text::printf("sent within %g–%g s", spec.fromSeconds, spec.toSeconds);
  std::string when;
  for (const auto& d : r.decisions)
    for (const auto& line : d.sent)
      if (line == spec.send) {
        when += (when.empty() ? "" : ", ") + text::printf("%.3f s", d.at);
        c.pass = c.pass || (d.at >= spec.fromSeconds && d.at <= spec.toSeconds);
      }
  c.actual = when.empty() ? "never sent" : "sent at " + when;
  r.checks.push_back(c);
}

void commandsCheck(const CheckSpec& spec, RunResult& r, const JudgeOptions& o) {
  CheckResult c = make("bee command log", spec);
  if (!o.scriptedSubject) {
    c.skipped = true;
    c.reason = "needs a scripted subject";
    r.checks.push_back(c);
    return;
  }
  std::vector<std::string> sent;
  for (const auto& d : r.decisions) sent.insert(sent.end(), d.sent.begin(), d.sent.end());
  const auto join = [](const std::vector<std::string>& v) {
    std::string s;
    for (const auto& l : v) s += (s.empty() ? "" : " | ") + l;
    return s.empty() ? std::string("(none)") : s;
  };
  c.expected = join(spec.sends);
  c.actual = join(sent);
  c.pass = sent == spec.sends;
  r.checks.push_back(c);
}

void budget(const CheckSpec& spec, RunResult& r) {
  CheckResult c = make("line budget", spec);
  bool exceeded = false;
  std::string detail;
  for (const auto& b : r.budgets) {
    exceeded = exceeded || b.exceeded;
    detail += (detail.empty() ? "" : ", ") + b.link +
              text::printf(" needs %.0f of %.0f bytes/s", b.neededBytesPerSecond,
                           b.capacityBytesPerSecond);
  }
  c.expected = spec.budgetExceeded ? "exceeded (detected and reported)" : "within the baud";
  c.actual = (exceeded ? "exceeded: " : "ok: ") + (detail.empty() ? std::string("no links") : detail);
  c.pass = !r.budgets.empty() && exceeded == spec.budgetExceeded;
  r.checks.push_back(c);
}

}  // namespace

std::uint64_t lossBound(const FaultSpec& f, double recordBytes, double rateHz,
                        double recoverySeconds) {
  const device::FaultKindInfo* info = f.kindInfo();
  return info ? device::lossBound(f.fault, *info, recordBytes, rateHz, recoverySeconds) : 0;
}

void judge(const Scenario& sc, RunResult& r, const JudgeOptions& o) {
  for (const auto& spec : sc.checks) {
    switch (spec.kind) {
      case CheckKind::Rate: rate(spec, r); break;
      case CheckKind::Loss: loss(sc, spec, r, o); break;
      case CheckKind::Latency: latency(spec, r); break;
      case CheckKind::Recovery: recovery(spec, r); break;
      case CheckKind::Angles: angles(spec, r, o); break;
      case CheckKind::Segment: segmentCheck(spec, r, o); break;
      case CheckKind::Command: commandCheck(spec, r, o); break;
      case CheckKind::Commands: commandsCheck(spec, r, o); break;
      case CheckKind::LineBudget: budget(spec, r); break;
    }
  }
}

}  // namespace director::scenario

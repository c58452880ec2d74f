// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements report.hpp: The bench's reports, as plain functions of a RunResult.
#include "scenario/report.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/body/text.hpp"

namespace director::scenario {
namespace {

namespace text = body::text;

using nlohmann::ordered_json;

// Figures to a microsecond (or a millionth): readable and exact to print.
double num(double x) {
  if (!std::isfinite(x)) return 0.0;
  return std::round(x * 1e6) / 1e6;
}

ordered_json distributionJson(const Distribution& d) {
  return {{"count", d.count}, {"p50", num(d.p50)}, {"p90", num(d.p90)},
          {"p99", num(d.p99)}, {"max", num(d.max)},  {"mean", num(d.mean)}};
}

ordered_json seriesJson(const std::vector<std::array<double, 2>>& points) {
  ordered_json a = ordered_json::array();
  for (const auto& p : points) a.push_back({num(p[0]), num(p[1])});
  return a;
}

}  // namespace

std::string xmlEscape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default:
        // Control characters other than tab and newline are not allowed in XML 1.0.
        if (static_cast<unsigned char>(c) < 0x20 && c != '\n' && c != '\t')
          out += '?';
        else
          out += c;
    }
  }
  return out;
}

std::string reportJson(const RunResult& r) {
  ordered_json j;
  j["scenario"] = r.scenario;
  j["file"] = r.file;
  j["description"] = r.description;
  j["mode"] = r.mode;
  j["rig"] = r.rig;
  j["seed"] = r.seed;
  j["duration_s"] = num(r.durationSeconds);
  j["passed"] = r.passed();
  j["failures"] = r.failures();
  ordered_json checks = ordered_json::array();
  for (const auto& c : r.checks)
    checks.push_back({{"name", c.name},
                      {"kind", c.kind},
                      {"expected", c.expected},
                      {"actual", c.actual},
                      {"pass", c.pass},
                      {"skipped", c.skipped},
                      {"reason", c.reason}});
  j["assertions"] = checks;
  ordered_json devices = ordered_json::array();
  for (const auto& d : r.devices) {
    ordered_json ia = ordered_json::array();
    devices.push_back({{"name", d.name},
                       {"kind", d.kind},
                       {"link", d.link},
                       {"nominal_hz", num(d.nominalHz)},
                       {"delivered_hz", num(d.deliveredHz)},
                       {"baud", num(d.baud)},
                       {"wire_ms_per_record", num(d.wireMsPerRecord)},
                       {"emitted", d.emitted},
                       {"received", d.received},
                       {"client_received", d.clientReceived},
                       {"lost", d.lost},
                       {"explained_loss", d.explainedLoss},
                       {"resyncs", d.resyncs},
                       {"resets", d.resets},
                       {"reconnections", d.reconnections},
                       {"stale_frames", d.staleFrames},
                       {"inter_arrival_ms", distributionJson(distributionOf(d.interArrivalMs))},
                       {"rate_series", seriesJson(d.rateSeries)}});
  }
  j["devices"] = devices;
  ordered_json latency = ordered_json::array();
  for (const auto& s : r.latency)
    latency.push_back({{"device", s.device}, {"stage", s.stage}, {"ms", distributionJson(s.ms)}});
  j["latency"] = latency;
  ordered_json budgets = ordered_json::array();
  for (const auto& b : r.budgets)
    budgets.push_back({{"link", b.link},
                       {"baud", num(b.baud)},
                       {"needed_bytes_per_s", num(b.neededBytesPerSecond)},
                       {"capacity_bytes_per_s", num(b.capacityBytesPerSecond)},
                       {"exceeded", b.exceeded}});
  j["line_budget"] = budgets;
  ordered_json faults = ordered_json::array();
  for (const auto& f : r.faults)
    faults.push_back({{"at", num(f.at)},
                      {"target", f.target},
                      {"kind", f.kind},
                      {"label", f.label},
                      {"device", f.device},
                      {"recovery_s", f.recoverySeconds ? ordered_json(num(*f.recoverySeconds))
                                                       : ordered_json(nullptr)}});
  j["faults"] = faults;
  ordered_json utterances = ordered_json::array();
  for (const auto& u : r.utterances)
    utterances.push_back({{"start", num(u.start)}, {"end", num(u.end)}, {"text", u.text}});
  j["utterances"] = utterances;
  ordered_json segments = ordered_json::array();
  for (const auto& s : r.segments)
    segments.push_back({{"id", s.id},
                        {"pair", s.pair},
                        {"start", num(s.start)},
                        {"end", num(s.end)},
                        {"peak_energy", num(s.peakEnergy)},
                        {"kept", s.kept}});
  j["segments"] = segments;
  ordered_json decisions = ordered_json::array();
  for (const auto& d : r.decisions)
    decisions.push_back(
        {{"at", num(d.at)}, {"kind", d.kind}, {"rule", d.rule}, {"sent", d.sent}});
  j["decisions"] = decisions;
  j["bee_commands"] = r.beeCommands;
  ordered_json angles = ordered_json::array();
  for (const auto& a : r.angles)
    angles.push_back({{"dof", a.dof},
                      {"max_error_deg", num(a.maxErrorDeg)},
                      {"rms_error_deg", num(a.rmsErrorDeg)}});
  j["angles"] = angles;
  j["energy_threshold"] = num(r.energyThreshold);
  j["body_frames"] = r.bodyFrames;
  j["client_frames"] = r.clientFrames;
  j["notes"] = r.notes;
  // Machine-dependent: the only part that differs between two virtual runs.
  ordered_json processes = ordered_json::array();
  for (const ProcessCpu& p : r.wall.processes)
    processes.push_back({{"name", p.name},
                         {"pid", p.pid},
                         {"user_seconds", num(p.userSeconds)},
                         {"system_seconds", num(p.systemSeconds)},
                         {"percent_of_one_core", num(p.percentOfOneCore)}});
  j["wall"] = {{"seconds", num(r.wall.seconds)},
               {"cpu_seconds", num(r.wall.cpuSeconds)},
               {"processes", processes},
               {"scenario_seconds_per_cpu_second", num(r.wall.scenarioSecondsPerCpuSecond)},
               {"started_at", r.wall.startedAt}};
  return j.dump(2) + "\n";
}

std::string junitXml(const RunResult& r) {
  std::size_t skipped = 0;
  for (const auto& c : r.checks) skipped += c.skipped ? 1 : 0;
  std::ostringstream o;
  o << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  o << "<testsuites name=\"director bench\" tests=\"" << r.checks.size() << "\" failures=\""
    << r.failures() << "\" skipped=\"" << skipped << "\">\n";
  o << "  <testsuite name=\"" << xmlEscape(r.scenario) << "\" tests=\"" << r.checks.size()
    << "\" failures=\"" << r.failures() << "\" skipped=\"" << skipped << "\" time=\""
    << text::printf("%.3f", r.wall.seconds) << "\">\n";
  o << "    <properties><property name=\"mode\" value=\"" << xmlEscape(r.mode)
    << "\"/><property name=\"seed\" value=\"" << r.seed << "\"/><property name=\"file\" value=\""
    << xmlEscape(r.file) << "\"/></properties>\n";
  for (const auto& c : r.checks) {
    o << "    <testcase classname=\"" << xmlEscape(r.scenario + "." + c.kind) << "\" name=\""
      << xmlEscape(c.name) << "\"";
    const std::string detail = "expected " + c.expected + "; actual " + c.actual +
                               (c.reason.empty() ? "" : "; " + c.reason);
    if (c.skipped) {
      o << ">\n      <skipped message=\"" << xmlEscape(c.reason) << "\"/>\n    </testcase>\n";
    } else if (!c.pass) {
      o << ">\n      <failure message=\"" << xmlEscape(detail) << "\"/>\n    </testcase>\n";
    } else {
      o << ">\n      <system-out>" << xmlEscape(detail) << "</system-out>\n    </testcase>\n";
    }
  }
  o << "  </testsuite>\n</testsuites>\n";
  return o.str();
}

std::string goldenText(const RunResult& r) {
  std::ostringstream o;
  o << "# golden: " << r.scenario << " (seed " << r.seed << ", " << r.durationSeconds << " s)\n";
  o << "# regenerate: scenarios/update-golden.sh\n";
  o << "[bee commands]\n";
  for (const auto& c : r.beeCommands) o << c << "\n";
  o << "[segments]\n";
  for (const auto& s : r.segments)
    if (s.kept)
      o << s.pair << " " << text::printf("%.1f", s.start) << " " << text::printf("%.1f", s.end)
        << "\n";
  o << "[faults]\n";
  for (const auto& f : r.faults)
    o << f.label << ": " << (f.recoverySeconds ? "recovered" : "not recovered") << "\n";
  o << "[assertions]\n";
  for (const auto& c : r.checks)
    o << (c.skipped ? "skip " : c.pass ? "pass " : "FAIL ") << c.name << "\n";
  return o.str();
}

std::string progressLine(const RunResult& r, double elapsed) {
  std::string line =
      text::printf("elapsed %5.1f", elapsed) + text::printf("/%.1f s", r.durationSeconds);
  for (const auto& d : r.devices) line += "  " + d.name + text::printf(" %.1f Hz", d.deliveredHz);
  if (r.checks.empty()) return line + "  assertions " + std::to_string(r.plannedChecks);
  std::size_t passed = 0;
  for (const auto& c : r.checks) passed += c.pass ? 1 : 0;
  line += "  checks " + std::to_string(passed) + "/" + std::to_string(r.checks.size());
  return line;
}

}  // namespace director::scenario

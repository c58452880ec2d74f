// SPDX-License-Identifier: MIT
/// @file
/// @brief index.html: one self-contained page, inline SVG drawn here, no scripts.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "scenario/report.hpp"

namespace director::scenario {
namespace {

constexpr const char* kColors[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd",
                                   "#8c564b", "#e377c2", "#17becf", "#7f7f7f", "#bcbd22"};

std::string f1(double x) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.1f", x);
  return buf;
}
std::string g(double x) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.4g", x);
  return buf;
}

struct Box {
  double x0 = 0, x1 = 1, y0 = 0, y1 = 1;
};

// Plot area 60..690 x 20..200 in a 700 × 240 view.
class Plot {
 public:
  Plot(std::string title, Box box, std::string xLabel, std::string yLabel)
      : title_(std::move(title)), box_(box), xLabel_(std::move(xLabel)), yLabel_(std::move(yLabel)) {
    if (box_.x1 <= box_.x0) box_.x1 = box_.x0 + 1;
    if (box_.y1 <= box_.y0) box_.y1 = box_.y0 + 1;
  }
  [[nodiscard]] double X(double x) const { return 60 + (x - box_.x0) / (box_.x1 - box_.x0) * 630; }
  [[nodiscard]] double Y(double y) const { return 200 - (y - box_.y0) / (box_.y1 - box_.y0) * 180; }
  void line(const std::vector<std::array<double, 2>>& pts, const char* color, const std::string& name,
            bool dashed = false) {
    if (pts.empty()) return;
    // At most ~1400 points per line keeps the page light.
    const std::size_t step = std::max<std::size_t>(1, pts.size() / 1400);
    body_ << "<polyline fill=\"none\" stroke=\"" << color << "\" stroke-width=\"1.2\""
          << (dashed ? " stroke-dasharray=\"4 3\"" : "") << " points=\"";
    for (std::size_t i = 0; i < pts.size(); i += step)
      body_ << f1(X(pts[i][0])) << "," << f1(Y(std::clamp(pts[i][1], box_.y0, box_.y1))) << " ";
    body_ << "\"><title>" << xmlEscape(name) << "</title></polyline>\n";
    legend_.push_back({name, color});
  }
  void hline(double y, const char* color, const std::string& name) {
    body_ << "<line x1=\"60\" x2=\"690\" y1=\"" << f1(Y(y)) << "\" y2=\"" << f1(Y(y))
          << "\" stroke=\"" << color << "\" stroke-dasharray=\"6 4\"/>\n";
    legend_.push_back({name, color});
  }
  void band(double x0, double x1, const char* color, const std::string& name) {
    body_ << "<rect x=\"" << f1(X(x0)) << "\" y=\"20\" width=\"" << f1(std::max(1.0, X(x1) - X(x0)))
          << "\" height=\"180\" fill=\"" << color << "\" fill-opacity=\"0.15\"><title>"
          << xmlEscape(name) << "</title></rect>\n";
  }
  void bar(double x0, double x1, double y, const char* color) {
    body_ << "<rect x=\"" << f1(X(x0)) << "\" y=\"" << f1(Y(y)) << "\" width=\""
          << f1(std::max(1.0, X(x1) - X(x0) - 1)) << "\" height=\"" << f1(200 - Y(y))
          << "\" fill=\"" << color << "\"/>\n";
  }
  void mark(double x, double row, const char* color, const std::string& text) {
    body_ << "<circle cx=\"" << f1(X(x)) << "\" cy=\"" << f1(Y(row)) << "\" r=\"4\" fill=\""
          << color << "\"><title>" << xmlEscape(text) << "</title></circle>\n";
  }
  void label(double x, double row, const std::string& text) {
    body_ << "<text x=\"" << f1(X(x) + 6) << "\" y=\"" << f1(Y(row) + 4)
          << "\" font-size=\"10\">" << xmlEscape(text) << "</text>\n";
  }
  [[nodiscard]] std::string svg() const {
    std::ostringstream o;
    o << "<figure><svg viewBox=\"0 0 700 " << (250 + 14 * ((legend_.size() + 3) / 4))
      << "\" width=\"700\" role=\"img\" xmlns=\"http://www.w3.org/2000/svg\">\n"
      << "<rect x=\"60\" y=\"20\" width=\"630\" height=\"180\" fill=\"#fafafa\" stroke=\"#999\"/>\n";
    for (int i = 0; i <= 4; ++i) {
      const double y = box_.y0 + (box_.y1 - box_.y0) * i / 4.0;
      const double x = box_.x0 + (box_.x1 - box_.x0) * i / 4.0;
      o << "<text x=\"56\" y=\"" << f1(Y(y) + 3) << "\" font-size=\"10\" text-anchor=\"end\">"
        << g(y) << "</text>";
      o << "<text x=\"" << f1(X(x)) << "\" y=\"214\" font-size=\"10\" text-anchor=\"middle\">"
        << g(x) << "</text>\n";
    }
    o << "<text x=\"375\" y=\"14\" font-size=\"12\" text-anchor=\"middle\" font-weight=\"bold\">"
      << xmlEscape(title_) << "</text>"
      << "<text x=\"375\" y=\"228\" font-size=\"10\" text-anchor=\"middle\">" << xmlEscape(xLabel_)
      << "</text><text x=\"12\" y=\"110\" font-size=\"10\" transform=\"rotate(-90 12 110)\" "
         "text-anchor=\"middle\">"
      << xmlEscape(yLabel_) << "</text>\n";
    o << body_.str();
    for (std::size_t i = 0; i < legend_.size(); ++i) {
      const double lx = 60 + static_cast<double>(i % 4) * 160;
      const double ly = 244 + static_cast<double>(i / 4) * 14;
      o << "<rect x=\"" << lx << "\" y=\"" << ly - 8 << "\" width=\"10\" height=\"8\" fill=\""
        << legend_[i].second << "\"/><text x=\"" << lx + 14 << "\" y=\"" << ly
        << "\" font-size=\"10\">" << xmlEscape(legend_[i].first) << "</text>\n";
    }
    o << "</svg></figure>\n";
    return o.str();
  }

 private:
  std::string title_;
  Box box_;
  std::string xLabel_, yLabel_;
  std::ostringstream body_;
  std::vector<std::pair<std::string, const char*>> legend_;
};

Box boxOf(const std::vector<const std::vector<std::array<double, 2>>*>& all, double duration) {
  Box b{0, duration, 0, 0};
  bool any = false;
  for (const auto* pts : all)
    for (const auto& p : *pts) {
      b.y0 = any ? std::min(b.y0, p[1]) : p[1];
      b.y1 = any ? std::max(b.y1, p[1]) : p[1];
      any = true;
    }
  const double pad = (b.y1 - b.y0) * 0.08 + 1e-9;
  b.y0 -= pad;
  b.y1 += pad;
  return b;
}

std::string ratePlot(const RunResult& r) {
  std::vector<const std::vector<std::array<double, 2>>*> all;
  for (const auto& d : r.devices) all.push_back(&d.rateSeries);
  Box b = boxOf(all, r.durationSeconds);
  b.y0 = 0;
  Plot p("Delivered rate per device (1 s windows)", b, "time (s)", "records/s");
  for (std::size_t i = 0; i < r.devices.size(); ++i)
    p.line(r.devices[i].rateSeries, kColors[i % 10], r.devices[i].name);
  for (const auto& f : r.faults) p.band(f.at, f.at + std::max(0.1, f.recoverySeconds.value_or(0.1)), "#d62728", f.label);
  return p.svg();
}

std::string histogram(const std::string& title, const std::vector<double>& values,
                      const char* color, const std::string& unit) {
  if (values.empty()) return "";
  std::vector<double> v = values;
  std::sort(v.begin(), v.end());
  // The range from the 0.5th to the 99.5th percentile, in 40 bins; the rest clamps to the ends.
  const double lo = percentile(v, 0.5), hi = std::max(percentile(v, 99.5), lo + 1e-6);
  constexpr int kBins = 40;
  std::vector<double> bins(kBins, 0.0);
  for (double x : v) {
    const int i = std::clamp(static_cast<int>((x - lo) / (hi - lo) * kBins), 0, kBins - 1);
    bins[static_cast<std::size_t>(i)] += 1;
  }
  const double top = *std::max_element(bins.begin(), bins.end());
  Plot p(title, {lo, hi, 0, top * 1.1}, unit, "count");
  for (int i = 0; i < kBins; ++i)
    p.bar(lo + (hi - lo) * i / kBins, lo + (hi - lo) * (i + 1) / kBins, bins[static_cast<std::size_t>(i)], color);
  return p.svg();
}

std::string latencyPlot(const RunResult& r) {
  // One bar group per stage of the "all" device: p50, p99, max.
  std::vector<const StageFigures*> stages;
  for (const auto& s : r.latency)
    if (s.device == "all") stages.push_back(&s);
  if (stages.empty()) return "";
  double top = 0;
  for (const auto* s : stages) top = std::max(top, s->ms.p99);
  Plot p("Latency per stage, all devices (p50 / p90 / p99; max in the table)",
         {0, static_cast<double>(stages.size()), 0, top * 1.15 + 1e-3}, "stage", "ms");
  for (std::size_t i = 0; i < stages.size(); ++i) {
    const double x = static_cast<double>(i);
    p.bar(x + 0.1, x + 0.35, stages[i]->ms.p50, kColors[0]);
    p.bar(x + 0.37, x + 0.62, stages[i]->ms.p90, kColors[3]);
    p.bar(x + 0.64, x + 0.89, stages[i]->ms.p99, kColors[1]);
    p.label(x + 0.05, top * 1.1, stages[i]->stage);
  }
  return p.svg();
}

std::string energyPlot(const RunResult& r) {
  if (r.energy.empty()) return "";
  std::vector<const std::vector<std::array<double, 2>>*> all;
  for (const auto& s : r.energy) all.push_back(&s.points);
  Box b = boxOf(all, r.durationSeconds);
  b.y0 = 0;
  b.y1 = std::max(b.y1, r.energyThreshold * 1.3);
  Plot p("Kinetic energy per joint pair (filtered), threshold and kept segments", b, "time (s)",
         "energy units");
  for (const auto& s : r.segments)
    if (s.kept) p.band(s.start, s.end, "#2ca02c", s.pair + " segment");
  for (std::size_t i = 0; i < r.energy.size(); ++i) p.line(r.energy[i].points, kColors[i % 10], r.energy[i].name);
  p.hline(r.energyThreshold, "#000", "threshold");
  return p.svg();
}

std::string anglePlots(const RunResult& r) {
  std::string out;
  for (const auto& a : r.angles) {
    Box b = boxOf({&a.scripted.points, &a.recovered.points}, r.durationSeconds);
    Plot p(a.dof + ": recovered against the script (max error " + g(a.maxErrorDeg) + "°)", b,
           "time (s)", "degrees");
    p.line(a.scripted.points, kColors[7], "scripted", true);
    p.line(a.recovered.points, kColors[1], "recovered");
    out += p.svg();
  }
  return out;
}

std::string timeline(const RunResult& r) {
  Plot p("Timeline: utterances, faults, segments, bee commands", {0, r.durationSeconds, 0, 4.5},
         "time (s)", "");
  for (const auto& u : r.utterances) {
    p.band(u.start, u.end, "#1f77b4", "\"" + u.text + "\"");
    p.mark(u.start, 4, kColors[0], "said \"" + u.text + "\"");
    p.label(u.start, 4, u.text);
  }
  for (const auto& f : r.faults) p.mark(f.at, 3, kColors[1], f.label);
  for (const auto& s : r.segments)
    if (s.kept) p.mark(s.start, 2, kColors[2], s.pair + " segment " + g(s.start) + "–" + g(s.end) + " s");
  for (const auto& d : r.decisions) {
    if (d.sent.empty()) continue;
    std::string text;
    for (const auto& l : d.sent) text += (text.empty() ? "" : "; ") + l;
    p.mark(d.at, 1, kColors[3], g(d.at) + " s: " + text);
    p.label(d.at, 1, d.sent.front());
  }
  return p.svg();
}

}  // namespace

std::string indexHtml(const RunResult& r) {
  std::ostringstream o;
  o << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>director bench: "
    << xmlEscape(r.scenario) << "</title>\n<style>body{font-family:sans-serif;max-width:760px;"
       "margin:1em auto;color:#222}table{border-collapse:collapse;font-size:13px}td,th{border:1px "
       "solid #ccc;padding:2px 6px;text-align:left}.pass{color:#2a7d2a}.fail{color:#c00;"
       "font-weight:bold}.skip{color:#888}figure{margin:0.5em 0}</style></head><body>\n";
  o << "<h1>" << xmlEscape(r.scenario) << " — "
    << (r.passed() ? "<span class=\"pass\">passed</span>" : "<span class=\"fail\">FAILED</span>")
    << "</h1>\n<p>" << xmlEscape(r.description) << "</p>\n<p>" << xmlEscape(r.file) << " · mode "
    << xmlEscape(r.mode) << " · rig " << xmlEscape(r.rig) << " · seed " << r.seed << " · "
    << g(r.durationSeconds) << " s · " << r.checks.size() << " assertions, " << r.failures()
    << " failed</p>\n";
  o << "<h2>Assertions</h2><table><tr><th>check</th><th>expected</th><th>actual</th><th></th></tr>\n";
  for (const auto& c : r.checks)
    o << "<tr><td>" << xmlEscape(c.name) << "</td><td>" << xmlEscape(c.expected) << "</td><td>"
      << xmlEscape(c.actual) << (c.reason.empty() ? "" : " (" + xmlEscape(c.reason) + ")")
      << "</td><td class=\"" << (c.skipped ? "skip\">skipped" : c.pass ? "pass\">pass" : "fail\">FAIL")
      << "</td></tr>\n";
  o << "</table>\n<h2>Devices</h2><table><tr><th>device</th><th>link</th><th>nominal Hz</th><th>"
       "delivered Hz</th><th>emitted</th><th>received</th><th>client</th><th>lost</th><th>"
       "resyncs</th><th>wire ms/record</th></tr>\n";
  for (const auto& d : r.devices)
    o << "<tr><td>" << xmlEscape(d.name) << "</td><td>" << xmlEscape(d.link) << "</td><td>"
      << g(d.nominalHz) << "</td><td>" << g(d.deliveredHz) << "</td><td>" << d.emitted
      << "</td><td>" << d.received << "</td><td>" << d.clientReceived << "</td><td>" << d.lost
      << "</td><td>" << d.resyncs << "</td><td>" << g(d.wireMsPerRecord) << "</td></tr>\n";
  o << "</table>\n";
  o << ratePlot(r);
  o << "<h2>Inter-arrival jitter</h2>\n";
  for (std::size_t i = 0; i < r.devices.size(); ++i)
    o << histogram(r.devices[i].name + ": time between decoded samples", r.devices[i].interArrivalMs,
                   kColors[i % 10], "ms");
  o << "<h2>Latency</h2><table><tr><th>device</th><th>stage</th><th>n</th><th>p50 ms</th><th>p90"
       "</th><th>p99</th><th>max</th></tr>\n";
  for (const auto& s : r.latency)
    o << "<tr><td>" << xmlEscape(s.device) << "</td><td>" << xmlEscape(s.stage) << "</td><td>"
      << s.ms.count << "</td><td>" << g(s.ms.p50) << "</td><td>" << g(s.ms.p90) << "</td><td>"
      << g(s.ms.p99) << "</td><td>" << g(s.ms.max) << "</td></tr>\n";
  o << "</table>\n" << latencyPlot(r);
  o << "<h2>Gesture</h2>\n" << energyPlot(r) << anglePlots(r);
  o << "<h2>Timeline</h2>\n" << timeline(r);
  o << "<h2>Bee commands</h2><pre>";
  for (const auto& c : r.beeCommands) o << xmlEscape(c) << "\n";
  o << "</pre>\n";
  if (!r.notes.empty()) {
    o << "<h2>Notes</h2><ul>";
    for (const auto& n : r.notes) o << "<li>" << xmlEscape(n) << "</li>";
    o << "</ul>\n";
  }
  o << "<p class=\"skip\">wall " << g(r.wall.seconds) << " s, CPU " << g(r.wall.cpuSeconds)
    << " s, started " << xmlEscape(r.wall.startedAt);
  for (const ProcessCpu& p : r.wall.processes)
    o << "; " << xmlEscape(p.name) << " (pid " << p.pid << "): user " << g(p.userSeconds)
      << " s, system " << g(p.systemSeconds) << " s, " << g(p.percentOfOneCore) << " % of one core";
  o << "</p>\n</body></html>\n";
  return o.str();
}

}  // namespace director::scenario

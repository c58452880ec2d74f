// SPDX-License-Identifier: MIT
/// @file
/// @brief Everything a bench run measured and decided, as plain data: the
///        input of the assertions (assertions.hpp) and of the report
///        writers (report.hpp). Times are seconds from the start of the run.
///
/// Everything outside `wall` is a function of the scenario and the seed in
/// a virtual run, so two virtual runs give byte-identical reports apart
/// from `wall`.
#pragma once
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace director::scenario {

/// Percentiles of one series, milliseconds.
struct Distribution {
  std::size_t count = 0;
  double p50 = 0.0, p90 = 0.0, p99 = 0.0, max = 0.0, mean = 0.0;
};
/// Nearest-rank percentiles of `values` (any order).
[[nodiscard]] Distribution distributionOf(std::vector<double> values);
/// The nearest-rank `p`-th percentile (0..100) of `values`; 0 when empty.
[[nodiscard]] double percentile(std::vector<double> values, double p);

/// One latency stage of one device (or "all"), with its raw samples for plots.
struct StageFigures {
  std::string device;
  std::string stage;  ///< wire, decode, model, client, end-to-end, device-to-decoded
  Distribution ms;
  std::vector<double> samplesMs;  ///< every sample, in order (plots, percentiles)
};

/// One device of the rig as the run saw it.
struct DeviceFigures {
  std::string name;     ///< the rig file's device name ("flock", "left-glove", ...)
  std::string kind;     ///< flock, bird, glove, eye
  std::string link;     ///< the link it is on
  double nominalHz = 0.0;
  double deliveredHz = 0.0;   ///< records decoded per second over the measured span
  double baud = 0.0;
  double recordBytes = 0.0;      ///< bytes of one record on the line
  double wireMsPerRecord = 0.0;  ///< what the baud imposes on one record (10 bits a byte)
  std::uint64_t emitted = 0;     ///< records the emulator sent whole (0: not known, real device)
  std::uint64_t received = 0;    ///< records the driver decoded
  std::uint64_t clientReceived = 0;  ///< frames the client received carrying this device's parts
  std::uint64_t lost = 0;        ///< the driver's own loss count (sequence gaps)
  std::uint64_t resyncs = 0;
  std::uint64_t resets = 0;
  std::uint64_t reconnections = 0;  ///< its link went away and came back (device::Counters)
  std::uint64_t staleFrames = 0;
  /// Records the faults account for (bytes they destroyed or silence they caused).
  std::uint64_t explainedLoss = 0;
  std::vector<std::array<double, 2>> rateSeries;  ///< (t, Hz) per 1 s window
  std::vector<double> interArrivalMs;             ///< between decoded samples
};

/// A fault as it fired.
struct FaultRecord {
  double at = 0.0;
  std::string target;  ///< link or device
  std::string kind;
  std::string label;
  /// Seconds from the fault to the first sample decoded after it; nullopt:
  /// the device never delivered again before the end.
  std::optional<double> recoverySeconds;
  std::string device;  ///< the device whose recovery was measured
};

struct UtteranceRecord {
  double start = 0.0, end = 0.0;
  std::string text;
};

struct SegmentRecord {
  std::uint64_t id = 0;
  std::string pair;
  double start = 0.0, end = 0.0;
  double peakEnergy = 0.0;
  bool kept = true;
};

/// One decision of the master controller (docs/director.md § Decisions).
struct DecisionRecord {
  double at = 0.0;
  std::string kind;  ///< command, waiting, fused, ...
  std::string rule;
  std::vector<std::string> sent;
  std::string json;  ///< control::decisionToJson, for the command log
};

/// A time series with a name, for plots.
struct Series {
  std::string name;
  std::vector<std::array<double, 2>> points;  ///< (t, value)
};

struct AngleFigures {
  std::string dof;
  double maxErrorDeg = 0.0;
  double rmsErrorDeg = 0.0;
  Series scripted;   ///< truth from the scripted subject
  Series recovered;  ///< what the body model computed
};

struct CheckResult {
  std::string name;      ///< "rate left-glove", unique within a run
  std::string kind;      ///< the check kind (rate, loss, ...)
  std::string expected;  ///< in words and numbers
  std::string actual;
  bool pass = false;
  bool skipped = false;  ///< did not apply (e.g. needs a scripted subject against a real rig)
  std::string reason;    ///< why it failed or was skipped
};

/// Figures that depend on the machine, not on the scenario (kept apart so
/// the rest of a virtual report is reproducible).
/// The CPU one process used during the run.
struct ProcessCpu {
  std::string name;  ///< what runs in it
  int pid = 0;
  double userSeconds = 0.0;
  double systemSeconds = 0.0;
  double percentOfOneCore = 0.0;  ///< (user + system) / wall time × 100
};

struct WallFigures {
  double seconds = 0.0;         ///< wall time of the run
  double cpuSeconds = 0.0;      ///< process CPU time of the run (all of `processes`)
  /// Every process of the run, each with its CPU: today one, `director
  /// bench` itself, which runs the emulators, the drivers, the model, the
  /// server and the client on its threads.
  std::vector<ProcessCpu> processes;
  double scenarioSecondsPerCpuSecond = 0.0;
  std::string startedAt;        ///< ISO 8601 UTC
};

struct RunResult {
  std::string scenario;     ///< its name
  std::string file;         ///< the scenario file
  std::string description;
  std::string mode;         ///< virtual, realtime, against-rig
  std::string rig;          ///< rig name
  std::uint64_t seed = 0;
  double durationSeconds = 0.0;
  std::vector<DeviceFigures> devices;
  std::vector<StageFigures> latency;
  /// Line budget: per link, the bytes per second the devices need against
  /// what the baud carries; exceeded when any link needs more.
  struct LinkBudget {
    std::string link;
    double baud = 0.0;
    double neededBytesPerSecond = 0.0;
    double capacityBytesPerSecond = 0.0;
    bool exceeded = false;
  };
  std::vector<LinkBudget> budgets;
  std::vector<FaultRecord> faults;
  std::vector<UtteranceRecord> utterances;
  std::vector<SegmentRecord> segments;
  std::vector<DecisionRecord> decisions;
  std::vector<std::string> beeCommands;  ///< every bee line sent, in order ("t s: line")
  std::vector<Series> energy;            ///< filtered kinetic energy per joint pair
  double energyThreshold = 0.0;
  std::vector<AngleFigures> angles;
  std::uint64_t bodyFrames = 0;
  std::uint64_t clientFrames = 0;
  std::vector<CheckResult> checks;
  std::size_t plannedChecks = 0;  ///< assertions in the scenario (before judging)
  WallFigures wall;
  std::vector<std::string> notes;  ///< what the run could not do, in words

  [[nodiscard]] bool passed() const;
  [[nodiscard]] std::size_t failures() const;
  [[nodiscard]] const DeviceFigures* device(const std::string& name) const;
};

}  // namespace director::scenario

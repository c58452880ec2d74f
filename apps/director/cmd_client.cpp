// SPDX-License-Identifier: MIT
/// @file
/// @brief `director client`: a Body Model Client on the command line (stream, polled or data
///        file), printing records as text, CSV or JSON lines with their latency, optionally
///        recording them. `director record`: the same session written to a body-data file, without
///        the printing.
#include <algorithm>
#include <iostream>
#include <memory>
#include <optional>
#include <vector>

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include "apps/director/commands.hpp"
#include "core/bms/features.hpp"
#include "io/signals.hpp"
#include "core/bms/values.hpp"
#include "server/bms_client.hpp"
#include "server/bms_server.hpp"
#include "server/recorder.hpp"
#include "server/sample_format.hpp"

namespace director::app {
namespace {

struct ClientCommand {
  std::string connect = "127.0.0.1:" + std::to_string(server::kDefaultPort);
  std::string file;
  std::string speed = "1";
  std::string parts = "LA,LH,RA,RH,EYE,HED,TOR";
  double rateHz = 50.0;
  std::string mode = "stream";
  std::uint64_t count = 0;
  double durationS = 0.0;
  std::string record;
  std::string format = "text";
  std::string level = "raw";
  std::string latency = "auto";
  std::string rig;
  std::string subject;
  double handshakeTimeoutS = 5.0;
  double idleTimeoutS = 10.0;
  bool print = true;  ///< false for `director record`
};

/// "max" or 0 → 0 (as fast as possible); otherwise a positive factor.
std::optional<double> parseSpeed(const std::string& text) {
  if (text == "max") return 0.0;
  try {
    std::size_t used = 0;
    const double v = std::stod(text, &used);
    if (used != text.size() || !(v >= 0)) return std::nullopt;
    return v;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

bool isLoopback(const std::string& endpoint) {
  const auto parsed = server::parseEndpoint(endpoint, nullptr);
  if (!parsed) return false;
  const std::string& host = parsed->first;
  return host == "localhost" || host == "::1" || host.rfind("127.", 0) == 0;
}

std::string formatMs(Duration d) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3f ms", toSeconds(d) * 1e3);
  return text;
}

std::string latencySummary(std::vector<Duration> latencies) {
  if (latencies.empty()) return "";
  std::sort(latencies.begin(), latencies.end());
  const auto at = [&](double q) {
    return latencies[static_cast<std::size_t>(q * static_cast<double>(latencies.size() - 1))];
  };
  return "; latency median " + formatMs(at(0.5)) + ", p99 " + formatMs(at(0.99)) + ", max " +
         formatMs(latencies.back());
}

int runClient(const ClientCommand& options) {
  const auto mask = body::parsePartList(options.parts);
  if (!mask || *mask == 0) {
    spdlog::error("--parts '{}' is not a list of LA, LH, RA, RH, EYE, HED, TOR", options.parts);
    return kExitUsage;
  }
  const auto mode = bms::parseMode(options.mode);
  const auto format = server::parseSampleFormat(options.format);
  // The feature level (thesis footnote 8): fixations and nods detected from the raw values.
  const bool features = options.level == "features";
  const auto level = features ? std::optional<bms::Level>(bms::Level::Raw)
                              : bms::parseLevel(options.level);
  if (features && (*mask & (body::kMaskEYE | body::kMaskHED)) == 0) {
    spdlog::error("--level features detects eye fixations (EYE) and head nods (HED): add one");
    return kExitUsage;
  }
  const auto speed = parseSpeed(options.speed);
  if (!mode || !format || !level || !speed) {
    spdlog::error("bad --mode, --format, --level or --speed");
    return kExitUsage;
  }
  if (*mode == bms::Mode::Stream && !(options.rateHz > 0)) {
    spdlog::error("--rate must be above 0 Hz in stream mode");
    return kExitUsage;
  }
  const bool dataFile = !options.file.empty();
  // Latency needs one clock: the same machine (or a file played at 1x);
  // WELCOME says when model time is a replay's (decided there).
  bool showLatency = options.latency == "yes" ||
                     (options.latency == "auto" && (dataFile || isLoopback(options.connect)));

  io::RealtimeRunner runner;
  server::ClientOptions clientOptions;
  clientOptions.connect = options.connect;
  clientOptions.file = options.file;
  clientOptions.config = {*mask, bms::toMilliHz(options.rateHz), *mode};
  clientOptions.fileSpeed = *speed;
  clientOptions.handshakeTimeout = fromSeconds(options.handshakeTimeoutS);
  // A slow stream or poll rate is no silence: three periods at least.
  const double idleS = options.idleTimeoutS > 0 && options.rateHz > 0
                           ? std::max(options.idleTimeoutS, 3.0 / options.rateHz)
                           : options.idleTimeoutS;
  clientOptions.idleTimeout = fromSeconds(idleS);

  std::unique_ptr<server::SessionRecorder> recorder;
  if (!options.record.empty()) {
    framing::TextHeader header{
        {"source", dataFile ? options.file : options.connect},
        {"parts", bms::partList(*mask)},
        {"rate-mhz", std::to_string(bms::toMilliHz(options.rateHz))},
        {"mode", std::string(bms::modeName(*mode))},
        {"created-by", options.print ? "director client" : "director record"}};
    char started[32];
    const std::time_t now = std::time(nullptr);
    std::tm utc{};
    gmtime_r(&now, &utc);
    std::strftime(started, sizeof started, "%Y-%m-%dT%H:%M:%SZ", &utc);
    header["started-utc"] = started;
    if (!options.rig.empty()) header["rig"] = options.rig;
    if (!options.subject.empty()) header["subject"] = options.subject;
    Status status;
    recorder = server::SessionRecorder::create(runner, options.record, header, status);
    if (!recorder) {
      spdlog::error("{}", status.reason());
      return kExitCheckFailed;
    }
  }

  std::optional<server::SampleFormatter> formatter;
  std::uint64_t received = 0;
  std::vector<Duration> latencies;
  std::optional<Status> ended;
  std::unique_ptr<server::BodyModelClient> client;
  PeriodicTimer poller(runner);
  bool badCsv = false;

  bms::FeatureDetector detector;
  std::optional<Instant> firstUpdate;
  const auto printFeature = [&](const bms::Feature& f) {
    const Instant origin = firstUpdate.value_or(kTimeZero);
    if (*format == server::SampleFormat::Json) {
      nlohmann::json j{{"feature", std::string(bms::featureKindName(f.kind))},
                       {"start_s", toSeconds(f.start - origin)},
                       {"end_s", toSeconds(f.end - origin)}};
      if (f.kind == bms::Feature::Kind::Fixation) {
        j["azimuth_deg"] = f.azimuthDeg;
        j["elevation_deg"] = f.elevationDeg;
        j["dispersion_deg"] = f.amplitudeDeg;
      } else {
        j["amplitude_deg"] = f.amplitudeDeg;
      }
      std::cout << j.dump() << '\n';
    } else {
      std::cout << bms::describe(f, origin) << '\n';
    }
  };

  server::BodyModelClient::Handlers handlers;
  handlers.welcome = [&](const bms::Welcome& w) {
    spdlog::info("connected to {} (session {}, protocol {}, rig '{}', subject '{}', model {} Hz)",
                 client->source(), w.sessionId, w.version, w.rig, w.subject,
                 bms::toHz(w.modelRateMilliHz));
    if (options.latency == "auto" && (w.flags & bms::kWelcomeReplayTimeline) != 0) {
      spdlog::info("the server replays a recording off its own clock: no latency figures");
      showLatency = false;
    }
    formatter.emplace(*format, *level, showLatency);
  };
  handlers.calibration = [&](const bms::Calibration& c) {
    spdlog::info("calibration {}: {}", c.configSequence, server::describe(c.config));
    if (*mode == bms::Mode::Polled && !poller.running()) {
      // Polled mode: the client asks at its rate.
      poller.startHz(runner.now(), options.rateHz > 0 ? options.rateHz : 10.0,
                     [&](std::int64_t, Instant) { client->poll(); });
    }
    if (!options.print || features) return;
    const auto text = formatter->calibration(c);
    if (!text) {
      spdlog::error("the parts changed mid-session; one CSV holds one set of columns");
      badCsv = true;
      runner.stop();
      return;
    }
    if (!text->empty()) std::cout << *text << '\n';
  };
  handlers.sample = [&](const bms::BodySample& s) {
    ++received;
    std::optional<Duration> latency;
    if (showLatency) {
      latency = s.receivedAt - s.record.modelUpdatedAt;
      latencies.push_back(*latency);
    }
    if (features) {
      if (!firstUpdate) firstUpdate = s.record.modelUpdatedAt;
      for (const bms::Feature& f : detector.add(s)) printFeature(f);
    } else if (options.print) {
      std::cout << formatter->sample(s, latency) << '\n';
    }
    if (options.count > 0 && received >= options.count) runner.stop();
  };
  handlers.ended = [&](const Status& s) {
    ended = s;
    runner.stop();
  };
  Status status;
  client = server::BodyModelClient::open(runner, clientOptions,
                                         recorder ? recorder->wrap(handlers) : handlers, status);
  if (!client) {
    spdlog::error("{}", status.reason());
    // A recording that cannot be used, or a --connect that is not HOST:PORT.
    return dataFile || status.code() == Errc::InvalidArgument ? kExitUnusable : kExitCheckFailed;
  }

  io::StopSignals signals(runner, [&](std::string_view) { runner.stop(); });
  Timer deadline(runner);
  if (options.durationS > 0)
    deadline.armAfter(fromSeconds(options.durationS), [&] { runner.stop(); });
  runner.run();
  poller.stop();
  client->close();
  if (features) {
    for (const bms::Feature& f : detector.finish()) printFeature(f);
  }
  std::cout.flush();

  int exit = kExitOk;
  if (ended) {
    const auto& error = client->session().serverError();
    const bool normalEnd = (error && error->code == bms::ErrorCode::ShuttingDown) ||
                           ended->reason().rfind("end of recording", 0) == 0;
    if (normalEnd && client->sourceDamaged()) {
      spdlog::error("{} (every record before the damage was {})", ended->reason(),
                    options.print ? "printed" : "recorded");
      exit = kExitDamaged;
    } else if (normalEnd) {
      spdlog::info("{}", ended->reason());
    } else {
      spdlog::error("{}", ended->reason());
      exit = kExitCheckFailed;
    }
  }
  if (badCsv) exit = kExitCheckFailed;
  if (recorder) {
    const Status s = recorder->close();
    if (!s) {
      spdlog::error("{}", s.reason());
      exit = kExitCheckFailed;
    } else {
      spdlog::info("recorded {} records to {}", recorder->records(), options.record);
    }
  }
  spdlog::info("received {} records ({} missed: dropped by the server for a slow reader){}",
               received, client->session().stats().recordsMissed, latencySummary(latencies));
  if (options.count > 0 && received < options.count && exit == kExitOk && ended) {
    spdlog::warn("the session ended after {} of {} records", received, options.count);
  }
  return exit;
}

void addSessionOptions(CLI::App* sub, const std::shared_ptr<ClientCommand>& o) {
  sub->add_option("--connect", o->connect, "The server, HOST:PORT")->capture_default_str();
  sub->add_option("--parts", o->parts, "Body parts, comma-separated: LA,LH,RA,RH,EYE,HED,TOR")
      ->capture_default_str();
  sub->add_option("--rate", o->rateHz, "Records per second (stream) or polls per second (polled)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  sub->add_option("--mode", o->mode, "stream: records at the rate; polled: a record per poll")
      ->check(CLI::IsMember({"stream", "polled"}))
      ->capture_default_str();
  sub->add_option("--count", o->count, "Stop after N records");
  sub->add_option("--duration", o->durationS, "Stop after S seconds")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--file", o->file,
                  "Data-file mode: read this body-data recording instead of a server");
  sub->add_option("--speed", o->speed,
                  "Data-file mode: 1 as recorded, N times faster, max as fast as possible")
      ->capture_default_str();
  sub->add_option("--handshake-timeout", o->handshakeTimeoutS,
                  "Give up (exit 1) if the server has not welcomed us within S seconds (0: wait)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  sub->add_option("--idle-timeout", o->idleTimeoutS,
                  "Give up (exit 1) if nothing arrives from the server for S seconds, or three "
                  "record or poll periods if longer (0: never)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
}

}  // namespace

void registerClientCommand(CLI::App& root, Action& action) {
  auto o = std::make_shared<ClientCommand>();
  CLI::App* sub = root.add_subcommand("client",
                                      "Receive body data from a Body Model Server (or a recording) "
                                      "and print it, one record per line");
  addSessionOptions(sub, o);
  sub->add_option("--format", o->format, "text, csv (named columns) or json (one object per line)")
      ->check(CLI::IsMember({"text", "csv", "json"}))
      ->capture_default_str();
  sub->add_option("--level", o->level,
                  "raw values, their first (velocity) or second (acceleration) derivative, or "
                  "features: eye fixations and head nods detected from the stream, one per line "
                  "(text or json)")
      ->check(CLI::IsMember({"raw", "velocity", "acceleration", "features"}))
      ->capture_default_str();
  sub->add_option("--latency", o->latency,
                  "Print latency (received - model updated): yes, no, or auto (a loopback server "
                  "shares the clock)")
      ->check(CLI::IsMember({"auto", "yes", "no"}))
      ->capture_default_str();
  sub->add_option("--record", o->record, "Also record the session to this body-data file");
  sub->add_option("--rig", o->rig, "Rig name for the recording's header (default: the server's)");
  sub->add_option("--subject", o->subject,
                  "Subject for the recording's header (default: the server's)");
  onChosen(sub, action, [o] { return runClient(*o); });
}

void registerRecordCommand(CLI::App& root, Action& action) {
  auto o = std::make_shared<ClientCommand>();
  o->print = false;
  o->latency = "no";
  CLI::App* sub = root.add_subcommand(
      "record", "Record body data from a Body Model Server to a body-data file");
  sub->add_option("--out,-o", o->record, "The recording to write (docs/bodydata-format.md)")
      ->required();
  addSessionOptions(sub, o);
  sub->add_option("--rig", o->rig, "Rig name for the header (default: the server's)");
  sub->add_option("--subject", o->subject, "Subject for the header (default: the server's)");
  onChosen(sub, action, [o] { return runClient(*o); });
}

}  // namespace director::app

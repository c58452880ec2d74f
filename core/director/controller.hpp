// SPDX-License-Identifier: MIT
/// @file
/// @brief The master controller (4.1, 4.2.3): speech commands and segmented
///        gestures in, graphical-body actions and bee commands out, every
///        decision logged with its inputs and instant.
///
/// Chapter 5's limits are designed out rather than reproduced:
/// - Commands are grammar rules with handlers (grammar.hpp); the only
///   state is data — the mapping options, the command history, a pending
///   gesture request — so "faster", "hold the head like this" or a new
///   bee command is one addRule() call, not new states.
/// - Speech and gesture arrive independently (onUtterance, onBodyFrame) on
///   the executor and are fused by their instants: a "fly like this" claims
///   the kept segment that overlaps [utterance start − lead, utterance end
///   + lag]; the segment may come before or after the words.
/// - A command history lets modifiers act on the last motor command.
#pragma once

#include <deque>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/creatures/animation.hpp"
#include "core/creatures/bee.hpp"
#include "core/creatures/gbody.hpp"
#include "core/director/commands.hpp"
#include "core/director/grammar.hpp"
#include "core/director/recording.hpp"
#include "core/director/utterance.hpp"
#include "core/executor.hpp"
#include "core/segment/features.hpp"
#include "core/segment/segmenter.hpp"
#include "core/segment/vertical.hpp"

namespace director::control {

/// Where bee command lines go: the in-process bee, or a TCP connection to
/// `director bee` (server/bee). The reply is the bee's answer to the line.
class BeeLink {
 public:
  virtual ~BeeLink() = default;
  virtual Status send(std::string_view line) = 0;
};

class InProcessBee final : public BeeLink {
 public:
  explicit InProcessBee(creatures::Bee& bee) : bee_(bee) {}
  Status send(std::string_view line) override { return bee_.execute(line); }

 private:
  creatures::Bee& bee_;
};

enum class DecisionKind : unsigned char {
  Command,         ///< a rule ran and acted (bee lines sent and/or body action)
  Waiting,         ///< a "like this" rule is waiting for its gesture
  Fused,           ///< a gesture was found for a waiting rule; commands sent
  NoGesture,       ///< a waiting rule's window closed without a gesture
  GestureIgnored,  ///< a kept segment that no utterance claimed
  Unknown,         ///< an utterance that matches no rule (ignored)
  Ignored,         ///< a rule that cannot act now (wrong mode, nothing to modify, ...)
};
[[nodiscard]] std::string_view decisionKindName(DecisionKind kind);

struct SegmentSummary {
  std::uint64_t id = 0;
  segment::JointPair pair = segment::JointPair::Shoulder;
  Instant start{};
  Instant end{};
  double peakEnergy = 0.0;
  std::size_t samples = 0;
};

struct Decision {
  std::uint64_t index = 0;  ///< 1, 2, ...
  Instant at{};             ///< executor time when it was taken
  DecisionKind kind = DecisionKind::Command;
  std::string rule;  ///< grammar rule name, empty for gesture-only decisions
  std::optional<Utterance> utterance;
  /// The words the rule was spotted in (a part of the utterance), with
  /// their instants: what fusion and postures are timed by.
  std::optional<Utterance> spoken;
  std::optional<SegmentSummary> segment;
  std::vector<std::string> sent;  ///< bee command lines, in order (data lines counted, not listed)
  std::vector<std::string> replies;  ///< "ok" or the error, one per sent line
  std::size_t dataLines = 0;
  std::string note;  ///< what was done or why not, in words
};

/// One decision as one JSON line (docs/director.md § Decisions).
[[nodiscard]] std::string decisionToJson(const Decision& decision);

struct HistoryEntry {
  Instant at{};
  std::string rule;
  std::vector<creatures::BeeCommand> commands;  ///< the motor commands sent
};

struct ControllerConfig {
  segment::SegmenterConfig segmenter;
  segment::VerticalConfig vertical;  ///< chapter 5.1: "bounce like this"
  /// The co-occurrence window of a "like this" command: a kept segment
  /// overlapping [first spoken word's start − lead, last spoken word's end
  /// + lag] is its gesture (docs/director.md § Fusion). The words are the
  /// command's own, not the whole utterance's.
  Duration gestureLead = std::chrono::seconds(2);
  Duration gestureLag = std::chrono::seconds(3);
  /// A kept segment no utterance claims within this time after its end is
  /// logged as ignored and forgotten.
  Duration segmentMemory = std::chrono::seconds(10);
  /// control's repeat n = max(1, round(this × segment length in seconds)):
  /// §4.2.3 "repeated n times, proportional to the length of the captured
  /// motion segment".
  double controlRepeatsPerSecond = 1.0;
  std::string defaultFly = "fly 30 0.5 0.5 0.5 0.5";        ///< §4.2.3
  std::string defaultBounce = "bounce 30 0.5 0.5 0.5 0.5";  ///< §4.2.3
  std::string defaultFlap = "flap 30 0.5 0.5 0.5 0.5";
  std::string defaultShake = "shake 5 0.5 0";
  std::string defaultPuff = "puff 2 0.5 0.5";
  /// The bee's physical ranges (creatures::BeeConfig), by which features
  /// of an example are normalised into motor-program parameters (5.4).
  creatures::BeeConfig bee;
  /// Repeat count of motor programs taken from an example (flap, shake,
  /// bounce "like this"); "fly like this" sizes its bounce to the control.
  std::uint32_t exampleRepeat = 30;
  segment::FeatureLimits features;
  double modifierStep = 0.25;  ///< "faster" adds this to the normalised speed
  std::uint32_t holdRepeat = 5;
  Duration maxRecording = std::chrono::minutes(5);
  creatures::BodyControl::Config body;
  Eigen::Vector3d partnerPlacementCm{0.0, 120.0, 110.0};
  bool startInBeeMode = false;  ///< the thesis's DMMS starts in body mode
};

class MasterController {
 public:
  MasterController(Executor& executor, BeeLink& bee, ControllerConfig config = {});
  ~MasterController();
  MasterController(const MasterController&) = delete;
  MasterController& operator=(const MasterController&) = delete;

  // --- inputs -----------------------------------------------------------
  /// One body-model update (the BMC's stream): segmenter, live mapping,
  /// recording, color map.
  void onBodyFrame(const body::BodyFrame& frame);
  /// One recognised utterance, whenever it arrives.
  void onUtterance(const Utterance& utterance);
  /// Takes utterances from a recogniser (or a TranscriptPlayer).
  void listen(SpeechSource& source);
  /// Adds the graphical bodies to `animator` and drives playback from its
  /// cycles; "animate the view" and "reset view" act on its camera.
  void attach(creatures::Animator& animator);

  // --- outputs ----------------------------------------------------------
  [[nodiscard]] const std::vector<Decision>& decisions() const { return decisions_; }
  void setDecisionSink(std::function<void(const Decision&)> sink) {
    decisionSink_ = std::move(sink);
  }
  /// Kept segments as the segmenter produces them.
  void setSegmentSink(std::function<void(const segment::Segment&)> sink) {
    segmentSink_ = std::move(sink);
  }
  /// "record motion" finished: the recording to save (apps write the file).
  void setRecordingSink(std::function<void(const Recording&)> sink) {
    recordingSink_ = std::move(sink);
  }
  [[nodiscard]] const std::vector<HistoryEntry>& history() const { return history_; }

  // --- extension --------------------------------------------------------
  using Handler = std::function<void(const Utterance&, const GrammarMatch&)>;
  /// Adds a command: a grammar rule, the mode it is valid in (nullopt:
  /// any) and its handler. Handlers use decide() and the accessors; the
  /// commands of commandTable() are bound at construction.
  void addRule(std::string name, std::string_view pattern, std::optional<Mode> mode,
               Handler handler);
  /// Sends bee lines and records the decision. `spoken` (the rule's own
  /// words) defaults to the whole utterance.
  const Decision& decide(DecisionKind kind, std::string rule, const Utterance* u, std::string note,
                         const std::vector<std::string>& lines = {},
                         std::optional<SegmentSummary> segment = std::nullopt,
                         const Utterance* spoken = nullptr);
  /// The words of `u` a match covers (its `first`/`count` index u.words).
  [[nodiscard]] static Utterance spokenWords(const Utterance& u, const GrammarMatch& m);

  // --- state ------------------------------------------------------------
  [[nodiscard]] Mode mode() const { return mode_; }
  [[nodiscard]] bool mapping() const { return mapping_; }
  [[nodiscard]] creatures::MapMode mapMode() const { return bcs_.mode(); }
  [[nodiscard]] bool colorMap() const { return colorMap_; }
  [[nodiscard]] bool recordingMotion() const { return recording_.has_value(); }
  [[nodiscard]] bool playingBack() const { return playback_.has_value(); }
  [[nodiscard]] bool partnerInteracting() const { return partnerStart_.has_value(); }
  [[nodiscard]] const std::optional<Recording>& savedMotion() const { return saved_; }
  /// A motion loaded from a file ("playback motion" and the partner use it).
  void loadMotion(Recording recording) { saved_ = std::move(recording); }
  creatures::GBody& body() { return *body_; }
  creatures::GBody* partner() { return partner_.get(); }
  segment::Segmenter& segmenter() { return segmenter_; }
  [[nodiscard]] bool gesturePending() const { return pending_.has_value(); }

 private:
  struct Rule {
    std::optional<Mode> mode;
    Handler handler;
  };
  struct Remembered {
    segment::Segment segment;
    bool claimed = false;
    std::unique_ptr<Timer> expiry;
  };
  struct RememberedVertical {
    segment::VerticalSegment segment;
    bool claimed = false;
  };
  /// What a "like this" command waits for, and what it sends once found.
  enum class Example : unsigned char { Joint, Vertical };
  struct Pending {
    Utterance utterance;
    Utterance spoken;
    std::string rule;
    Example example = Example::Joint;
    Instant windowStart{};
    Instant windowEnd{};
  };

  void installRules();
  /// Binds a handler to a rule of commandTable() (its mode from the table).
  void bind(std::string_view name, Handler handler);
  void supersedePending();
  void onSegmentKept(const segment::Segment& s);
  void tryFuse(bool windowClosed);
  void fuse(Remembered& r);
  void fuseVertical(RememberedVertical& r);
  void waitForExample(const Utterance& u, const GrammarMatch& m, Example example);
  void modify(const Utterance& u, const GrammarMatch& m, Modifier modifier,
              std::optional<creatures::BeeVerb> verb);
  void sendMotor(const Utterance& u, const GrammarMatch& m, creatures::BeeVerb verb,
                 const std::string& defaultLine, std::string note);
  void holdPosture(const Utterance& u, const GrammarMatch& m);
  void finishRecording(const Utterance* u);
  void cycle(std::int64_t k, Instant at);
  void paintEnergy(const segment::EnergySample& e);
  std::vector<std::string> sendLines(const std::vector<std::string>& lines,
                                     std::vector<std::string>& replies);

  Executor& executor_;
  BeeLink& bee_;
  ControllerConfig config_;
  Grammar grammar_;
  std::map<std::string, Rule> rules_;
  segment::Segmenter segmenter_;
  creatures::BodyControl bcs_;
  creatures::BodyControl playbackBcs_;
  std::unique_ptr<creatures::BodyControl> partnerBcs_;
  std::unique_ptr<creatures::GBody> body_;
  std::unique_ptr<creatures::GBody> partner_;
  creatures::Animator* animator_ = nullptr;

  Mode mode_ = Mode::Body;
  bool mapping_ = false;
  bool colorMap_ = false;
  std::optional<Recording> recording_;
  std::optional<Recording> saved_;
  std::optional<Instant> playback_;
  std::optional<Instant> partnerStart_;
  std::deque<body::BodyFrame> recent_;  ///< frames of the last few seconds, for postures
  std::deque<Remembered> memory_;
  segment::VerticalSegmenter vertical_;
  std::deque<RememberedVertical> verticalMemory_;
  std::optional<Pending> pending_;
  Timer pendingTimer_;
  std::vector<HistoryEntry> history_;
  std::vector<Decision> decisions_;
  std::function<void(const Decision&)> decisionSink_;
  std::function<void(const segment::Segment&)> segmentSink_;
  std::function<void(const Recording&)> recordingSink_;
};

}  // namespace director::control

// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements bee_service.hpp: The bee as a service.
#include "server/bee/bee_service.hpp"

#include "core/text.hpp"

namespace director::beeserver {

BeeService::BeeService(Executor& executor, creatures::BeeConfig config)
    : executor_(executor), bee_(std::move(config)) {
  animator_.add(bee_);
  animator_.setFrameSink([this](const creatures::AnimationFrame& f) {
    if (sink_) sink_(f, creatures::frameToJson(f));
  });
}

BeeService::~BeeService() {
  animator_.stop();
}

void BeeService::start(Instant first) {
  animator_.start(executor_, first);
}

std::optional<std::string> BeeService::handle(std::string_view line, ClientState& client) {
  auto reply = answer(line, client);
  if (reply && commandLog_) commandLog_(line, *reply);
  return reply;
}

std::optional<std::string> BeeService::answer(std::string_view line, ClientState& client) {
  auto parsed = creatures::parseBeeCommand(line);
  if (parsed.status && !parsed.command) return std::nullopt;  // blank or comment
  ++client.lines;
  const auto fail = [&](const Status& s) {
    ++client.errors;
    ++rejected_;
    // Reasons quote the client's words: made printable and cut short, so a
    // line of binary is neither echoed raw nor amplified.
    return "error " + text::printable(s.reason(), kMaxReason);
  };
  if (!parsed.status) return fail(parsed.status);
  const auto& cmd = *parsed.command;
  if (cmd.verb == creatures::BeeVerb::Frames) {
    client.frames = cmd.on;
    return "ok";
  }
  const Status s = bee_.execute(cmd);
  if (!s) return fail(s);
  ++commands_;
  if (cmd.verb == creatures::BeeVerb::Quit) client.closing = true;
  return "ok";
}

}  // namespace director::beeserver

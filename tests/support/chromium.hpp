// SPDX-License-Identifier: MIT
/// @file
/// @brief A headless Chromium for the browser tests, driven over the
///        DevTools protocol on a pipe (--remote-debugging-pipe): a small CDP
///        client on the test's real-time runner, so the page and the server
///        under test run on one thread and every wait is a wait on an event
///        with a deadline.
///
/// Debian's /usr/bin/chromium, with the flags that work on the shared
/// machine (HELPER_GUIDE) and a fresh profile directory. Messages are JSON
/// separated by NUL bytes (fd 3 in, fd 4 out). The page's console errors,
/// uncaught exceptions and failed loads are collected as they arrive.
#pragma once

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <deque>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "io/asio.hpp"
#include "io/runner.hpp"

namespace director::testing {

inline constexpr const char* kChromium = "/usr/bin/chromium";

class Chromium {
 public:
  using Json = nlohmann::json;

  /// Starts the browser; its stderr goes to `logFile`. ok() says whether
  /// it runs (error() why not).
  Chromium(io::RealtimeRunner& runner, const std::filesystem::path& logFile)
      : runner_(runner), in_(runner.context()), out_(runner.context()) {
    profile_ =
        std::filesystem::temp_directory_path() /
        ("director-chromium-" + std::to_string(getpid()) + "-" + std::to_string(counter()++));
    std::filesystem::remove_all(profile_);
    std::filesystem::create_directories(profile_);
    int toBrowser[2];
    int fromBrowser[2];
    if (pipe(toBrowser) != 0 || pipe(fromBrowser) != 0) {
      error_ = "pipe failed";
      return;
    }
    const int log = ::open(logFile.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    pid_ = fork();
    if (pid_ == 0) {
      // fd 3: commands in; fd 4: replies and events out. Move the ends
      // above 4 first so the dup2s cannot clobber each other.
      const int readEnd = fcntl(toBrowser[0], F_DUPFD, 10);
      const int writeEnd = fcntl(fromBrowser[1], F_DUPFD, 10);
      dup2(readEnd, 3);
      dup2(writeEnd, 4);
      if (log >= 0) dup2(log, STDERR_FILENO);
      const int null = ::open("/dev/null", O_RDWR);
      dup2(null, STDIN_FILENO);
      dup2(null, STDOUT_FILENO);
      for (int fd = 5; fd < 1024; ++fd) close(fd);
      const std::string profile = "--user-data-dir=" + profile_.string();
      execl(kChromium, kChromium, "--headless", "--no-sandbox", "--disable-gpu",
            "--enable-unsafe-swiftshader", "--disable-quic", "--no-first-run",
            "--disable-background-networking", "--disable-component-update", "--disable-sync",
            "--disable-extensions", "--disable-default-apps", "--mute-audio",
            "--no-default-browser-check", "--password-store=basic", "--use-mock-keychain",
            "--disable-features=Translate,MediaRouter,OptimizationHints", "--window-size=1280,800",
            "--remote-debugging-pipe", profile.c_str(), "about:blank", static_cast<char*>(nullptr));
      _exit(127);
    }
    if (log >= 0) close(log);
    close(toBrowser[0]);
    close(fromBrowser[1]);
    if (pid_ < 0) {
      error_ = "fork failed";
      return;
    }
    in_.assign(fromBrowser[0]);
    out_.assign(toBrowser[1]);
    read();
    // The browser answers once it is up.
    const Json version = call("Browser.getVersion", {}, std::chrono::seconds(30), false);
    if (!version.contains("product")) {
      error_ = "no answer from " + std::string(kChromium) + ": " + version.dump();
      return;
    }
    product_ = version["product"].get<std::string>();
  }

  ~Chromium() {
    if (pid_ > 0) {
      if (error_.empty()) call("Browser.close", {}, std::chrono::seconds(5), false);
      boost::system::error_code ignored;
      in_.close(ignored);
      out_.close(ignored);
      // Give it the time Browser.close needs, then make sure.
      for (int i = 0; i < 50 && waitpid(pid_, nullptr, WNOHANG) == 0; ++i) {
        runner_.runUntil([] { return false; }, std::chrono::milliseconds(20));
      }
      if (waitpid(pid_, nullptr, WNOHANG) == 0) {
        kill(pid_, SIGKILL);
        waitpid(pid_, nullptr, 0);
      }
    }
    std::error_code ec;
    std::filesystem::remove_all(profile_, ec);
  }
  Chromium(const Chromium&) = delete;
  Chromium& operator=(const Chromium&) = delete;

  [[nodiscard]] bool ok() const { return error_.empty(); }
  [[nodiscard]] const std::string& error() const { return error_; }
  [[nodiscard]] const std::string& product() const { return product_; }

  /// One command; its `result`, or an object with "error" (the browser's
  /// error, or a timeout).
  Json call(const std::string& method, Json params, std::chrono::milliseconds timeout,
            bool inPage = true) {
    const std::int64_t id = nextId_++;
    Json message{{"id", id}, {"method", method}, {"params", std::move(params)}};
    if (inPage && !session_.empty()) message["sessionId"] = session_;
    auto text = std::make_shared<std::string>(message.dump());
    text->push_back('\0');
    boost::asio::async_write(out_, boost::asio::buffer(*text), [text](auto, auto) {});
    const bool answered =
        runner_.runUntil([&] { return replies_.count(id) > 0 || closed_; }, timeout);
    if (!answered || !replies_.count(id))
      return Json{{"error", closed_ ? "the browser closed its pipe" : "no reply to " + method}};
    Json reply = std::move(replies_[id]);
    replies_.erase(id);
    if (reply.contains("error")) return Json{{"error", reply["error"]}};
    return reply.value("result", Json::object());
  }

  /// Opens `url` in a new page and waits for its load event. The page's
  /// console and errors are watched from before the first byte.
  bool open(const std::string& url, std::chrono::milliseconds timeout, std::string* why) {
    const Json target = call("Target.createTarget", {{"url", "about:blank"}}, timeout, false);
    if (!target.contains("targetId")) return fail(why, "createTarget: " + target.dump());
    const Json attached =
        call("Target.attachToTarget", {{"targetId", target["targetId"]}, {"flatten", true}},
             timeout, false);
    if (!attached.contains("sessionId")) return fail(why, "attachToTarget: " + attached.dump());
    session_ = attached["sessionId"].get<std::string>();
    for (const char* domain : {"Page.enable", "Runtime.enable", "Log.enable"}) {
      if (const Json r = call(domain, Json::object(), timeout); r.contains("error"))
        return fail(why, std::string(domain) + ": " + r.dump());
    }
    loaded_ = false;
    const Json nav = call("Page.navigate", {{"url", url}}, timeout);
    if (nav.contains("error") || nav.contains("errorText"))
      return fail(why, "navigate: " + nav.dump());
    if (!runner_.runUntil([&] { return loaded_; }, timeout))
      return fail(why, "no load event from " + url);
    return true;
  }

  /// Evaluates `expression` in the page (a promise is awaited) and returns
  /// its value; nullopt with the reason on an exception or a timeout.
  std::optional<Json> evaluate(const std::string& expression, std::chrono::milliseconds timeout,
                               std::string* why = nullptr) {
    const Json r = call("Runtime.evaluate",
                        {{"expression", expression},
                         {"awaitPromise", true},
                         {"returnByValue", true},
                         {"timeout", timeout.count()}},
                        timeout + std::chrono::seconds(2));
    if (r.contains("error")) {
      fail(why, r.dump());
      return std::nullopt;
    }
    if (r.contains("exceptionDetails")) {
      const Json& d = r["exceptionDetails"];
      fail(why, d.contains("exception") ? d["exception"].value("description", d.dump())
                                        : d.value("text", d.dump()));
      return std::nullopt;
    }
    const Json& result = r["result"];
    if (result.value("type", "") == "undefined") return Json();
    if (!result.contains("value")) {
      fail(why, "not a JSON value: " + result.dump());
      return std::nullopt;
    }
    return result["value"];
  }

  /// Types text into the focused element, as a keyboard would insert it.
  bool insertText(const std::string& text) {
    return !call("Input.insertText", {{"text", text}}, std::chrono::seconds(5)).contains("error");
  }
  /// Presses and releases Enter in the focused element.
  bool pressEnter() {
    Json key{{"key", "Enter"},
             {"code", "Enter"},
             {"windowsVirtualKeyCode", 13},
             {"nativeVirtualKeyCode", 13}};
    Json down = key;
    down["type"] = "keyDown";
    down["text"] = "\r";
    Json up = key;
    up["type"] = "keyUp";
    return !call("Input.dispatchKeyEvent", down, std::chrono::seconds(5)).contains("error") &&
           !call("Input.dispatchKeyEvent", up, std::chrono::seconds(5)).contains("error");
  }

  /// A PNG of the page as shown.
  bool screenshot(const std::filesystem::path& png, std::string* why = nullptr) {
    const Json r = call("Page.captureScreenshot", {{"format", "png"}}, std::chrono::seconds(20));
    if (!r.contains("data")) return fail(why, "captureScreenshot: " + r.dump());
    const std::string bytes = decodeBase64(r["data"].get<std::string>());
    std::ofstream f(png, std::ios::binary);
    f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    return static_cast<bool>(f) || fail(why, "cannot write " + png.string());
  }

  /// console.error calls, uncaught exceptions and failed loads, in order.
  [[nodiscard]] const std::vector<std::string>& consoleErrors() const { return errors_; }
  /// Every console message (for a failing test's output).
  [[nodiscard]] const std::vector<std::string>& console() const { return console_; }

  static std::string decodeBase64(const std::string& in) {
    std::string out;
    out.reserve(in.size() * 3 / 4);
    unsigned value = 0;
    int bits = -8;
    for (const unsigned char c : in) {
      int d;
      if (c >= 'A' && c <= 'Z')
        d = c - 'A';
      else if (c >= 'a' && c <= 'z')
        d = c - 'a' + 26;
      else if (c >= '0' && c <= '9')
        d = c - '0' + 52;
      else if (c == '+')
        d = 62;
      else if (c == '/')
        d = 63;
      else
        continue;  // '=' padding, line breaks
      value = (value << 6) | static_cast<unsigned>(d);
      bits += 6;
      if (bits >= 0) {
        out.push_back(static_cast<char>((value >> bits) & 0xFF));
        bits -= 8;
      }
    }
    return out;
  }

 private:
  static int& counter() {
    static int n = 0;
    return n;
  }

  static bool fail(std::string* why, std::string reason) {
    if (why) *why = std::move(reason);
    return false;
  }

  void read() {
    boost::asio::async_read_until(
        in_, buffer_, '\0', [this](const boost::system::error_code& e, std::size_t n) {
          if (e) {
            closed_ = true;
            return;
          }
          std::string text(
              boost::asio::buffers_begin(buffer_.data()),
              boost::asio::buffers_begin(buffer_.data()) + static_cast<std::ptrdiff_t>(n) - 1);
          buffer_.consume(n);
          onMessage(text);
          read();
        });
  }

  void onMessage(const std::string& text) {
    Json m = Json::parse(text, nullptr, false);
    if (m.is_discarded()) return;
    if (m.contains("id")) {
      if (!m["id"].is_number_integer()) {
        errors_.push_back("DevTools: " + m.dump().substr(0, 300));  // a reply to nothing we sent
        return;
      }
      const auto id = m["id"].get<std::int64_t>();  // before the move below
      replies_[id] = std::move(m);
      return;
    }
    const std::string method = m.value("method", "");
    const Json& p = m.contains("params") ? m["params"] : Json::object();
    if (method == "Page.loadEventFired") {
      loaded_ = true;
    } else if (method == "Runtime.consoleAPICalled") {
      std::string line = p.value("type", "") + ":";
      for (const Json& a : p.value("args", Json::array()))
        line += " " + (a.contains("value") ? a["value"].dump() : a.value("description", ""));
      console_.push_back(line);
      if (p.value("type", "") == "error" || p.value("type", "") == "assert")
        errors_.push_back(line);
    } else if (method == "Runtime.exceptionThrown") {
      const Json& d = p["exceptionDetails"];
      errors_.push_back("exception: " + (d.contains("exception")
                                             ? d["exception"].value("description", d.dump())
                                             : d.value("text", d.dump())));
    } else if (method == "Log.entryAdded") {
      const Json& e = p["entry"];
      const std::string line =
          "log " + e.value("level", "") + ": " + e.value("text", "") + " " + e.value("url", "");
      console_.push_back(line);
      if (e.value("level", "") == "error") errors_.push_back(line);
    } else if (method == "Inspector.targetCrashed") {
      errors_.push_back("the page crashed");
    }
  }

  io::RealtimeRunner& runner_;
  boost::asio::posix::stream_descriptor in_;
  boost::asio::posix::stream_descriptor out_;
  boost::asio::streambuf buffer_;
  std::filesystem::path profile_;
  pid_t pid_ = -1;
  std::string error_;
  std::string product_;
  std::string session_;
  std::int64_t nextId_ = 1;
  std::map<std::int64_t, Json> replies_;
  std::vector<std::string> errors_;
  std::vector<std::string> console_;
  bool loaded_ = false;
  bool closed_ = false;
};

}  // namespace director::testing

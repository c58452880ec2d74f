// SPDX-License-Identifier: MIT
/// @file
/// @brief The TCP BeeLink: commands written as bee-protocol lines with bounded queues, replies and
///        animation frames read back and parsed (bee_link.hpp, docs/bee-protocol.md).
#include "server/bee/bee_link.hpp"

#include "core/creatures/bee_protocol.hpp"
#include "io/asio.hpp"
#include "server/bee/bee_server.hpp"

namespace director::beeserver {

using boost::asio::ip::tcp;

namespace {

std::string endpointText(const std::string& host, std::uint16_t port) {
  return host + ":" + std::to_string(port);
}

std::optional<tcp::endpoint> endpointOf(const std::string& host, std::uint16_t port,
                                        Status& status) {
  boost::system::error_code error;
  const auto address =
      boost::asio::ip::make_address(host == "localhost" ? "127.0.0.1" : host, error);
  if (error) {
    status = {Errc::InvalidArgument, "bee link: '" + host + "' is not an IP address"};
    return std::nullopt;
  }
  return tcp::endpoint(address, port);
}

}  // namespace

struct TcpBeeLink::Impl {
  Impl(std::string h, std::uint16_t p, tcp::endpoint e, TcpBeeLinkOptions o)
      : host(std::move(h)), port(p), endpoint(e), options(o), input(kMaxLine) {}

  /// Runs the operation `start` begins until it completes or `timeout`
  /// passes (then cancels it); false on timeout.
  template <class Start>
  bool run(Duration timeout, Start start, boost::system::error_code& result) {
    bool done = false;
    start([&](const boost::system::error_code& e) {
      done = true;
      result = e;
    });
    context.restart();
    context.run_for(timeout);
    if (!done) {
      boost::system::error_code ignored;
      socket.cancel(ignored);
      context.restart();
      context.run();  // the cancelled operation's handler
      return false;
    }
    return true;
  }

  Status connect() {
    boost::system::error_code ignored;
    socket.close(ignored);
    input.consume(input.size());
    boost::system::error_code error;
    const bool inTime = run(
        options.connectTimeout,
        [&](auto done) {
          socket.async_connect(endpoint, [done](const boost::system::error_code& e) { done(e); });
        },
        error);
    if (!inTime)
      return {Errc::Timeout, "bee link: no answer from " + endpointText(host, port) + " within " +
                                 std::to_string(toSeconds(options.connectTimeout)) + " s"};
    if (error) {
      socket.close(ignored);
      return {Errc::IoError, "bee link: cannot connect to " + endpointText(host, port) + ": " +
                                 error.message() + " (is `director bee --listen " +
                                 endpointText(host, port) + "` running?)"};
    }
    socket.set_option(tcp::no_delay(true), ignored);
    open = true;
    return Status::ok();
  }

  void drop() {
    open = false;
    boost::system::error_code ignored;
    socket.close(ignored);
  }

  std::string host;
  std::uint16_t port;
  tcp::endpoint endpoint;
  TcpBeeLinkOptions options;
  boost::asio::io_context context{1};
  tcp::socket socket{context};
  boost::asio::streambuf input;
  bool open = false;
};

TcpBeeLink::TcpBeeLink(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

TcpBeeLink::~TcpBeeLink() {
  impl_->drop();
}

std::unique_ptr<TcpBeeLink> TcpBeeLink::connect(const std::string& host, std::uint16_t port,
                                                Status& status, TcpBeeLinkOptions options) {
  const auto endpoint = endpointOf(host, port, status);
  if (!endpoint) return nullptr;
  auto impl = std::make_unique<Impl>(host, port, *endpoint, options);
  status = impl->connect();
  if (!status) return nullptr;
  return std::unique_ptr<TcpBeeLink>(new TcpBeeLink(std::move(impl)));
}

std::string TcpBeeLink::address() const {
  return endpointText(impl_->host, impl_->port);
}

bool TcpBeeLink::connected() const {
  return impl_->open;
}

Status TcpBeeLink::send(std::string_view line) {
  if (line.find('\n') != std::string_view::npos)
    return {Errc::InvalidArgument, "bee link: one command per call (the line has a newline)"};
  if (line.size() >= kMaxLine)
    return {Errc::InvalidArgument,
            "bee link: line longer than the bee accepts (" + std::to_string(kMaxLine) + " bytes)"};
  const auto parsed = creatures::parseBeeCommand(line);
  if (parsed.status && !parsed.command) return Status::ok();  // blank or comment: no reply
  if (parsed.command && parsed.command->verb == creatures::BeeVerb::Frames)
    return {Errc::Unsupported,
            "bee link: 'frames' would interleave frames with the replies; "
            "frames come on a connection of their own (BeeFrameFeed)"};
  Impl& c = *impl_;
  if (!c.open) {
    if (Status s = c.connect(); !s) return s;
    ++reconnects_;
  }
  const auto started = std::chrono::steady_clock::now();
  const std::string out = std::string(line) + "\n";
  boost::system::error_code error;
  const auto lost = [&](std::string what) -> Status {
    c.drop();
    return {Errc::Closed, "bee link: " + what + " (" + endpointText(c.host, c.port) + ")"};
  };
  if (!c.run(
          c.options.replyTimeout,
          [&](auto done) {
            boost::asio::async_write(
                c.socket, boost::asio::buffer(out),
                [done](const boost::system::error_code& e, std::size_t) { done(e); });
          },
          error)) {
    c.drop();
    return {Errc::Timeout, "bee link: could not send '" + std::string(line.substr(0, 60)) +
                               "' within the reply timeout"};
  }
  if (error) return lost("the connection is closed: " + error.message());
  ++sent_;
  std::size_t n = 0;
  if (!c.run(
          c.options.replyTimeout,
          [&](auto done) {
            boost::asio::async_read_until(
                c.socket, c.input, '\n',
                [done, &n](const boost::system::error_code& e, std::size_t size) {
                  n = size;
                  done(e);
                });
          },
          error)) {
    c.drop();
    return {Errc::Timeout, "bee link: no reply to '" + std::string(line.substr(0, 60)) +
                               "' within " + std::to_string(toSeconds(c.options.replyTimeout)) +
                               " s"};
  }
  if (error) return lost("the bee closed the connection before replying: " + error.message());
  std::string reply(
      boost::asio::buffers_begin(c.input.data()),
      boost::asio::buffers_begin(c.input.data()) + static_cast<std::ptrdiff_t>(n) - 1);
  c.input.consume(n);
  if (!reply.empty() && reply.back() == '\r') reply.pop_back();
  lastRoundTrip_ = std::chrono::duration_cast<Duration>(std::chrono::steady_clock::now() - started);
  // `quit` is answered, then the bee closes this connection.
  if (parsed.command && parsed.command->verb == creatures::BeeVerb::Quit) c.drop();
  if (reply == "ok") return Status::ok();
  if (reply.rfind("error ", 0) == 0) return {Errc::InvalidArgument, reply.substr(6)};
  c.drop();
  return {Errc::Protocol, "bee link: unexpected reply '" + reply.substr(0, 80) + "'"};
}

struct BeeFrameFeed::Impl : std::enable_shared_from_this<BeeFrameFeed::Impl> {
  Impl(io::RealtimeRunner& r, std::string h, std::uint16_t p)
      : runner(r), host(std::move(h)), port(p), socket(r.context()), input(kMaxLine) {}

  void fail(const Status& s) {
    if (stopped) return;
    stopped = true;
    boost::system::error_code ignored;
    socket.close(ignored);
    if (onError) onError(s);
  }

  void read() {
    boost::asio::async_read_until(
        socket, input, '\n',
        [self = shared_from_this()](const boost::system::error_code& e, std::size_t n) {
          if (self->stopped) return;
          if (e) {
            self->fail({Errc::Closed, "bee frames: the connection to " +
                                          endpointText(self->host, self->port) +
                                          " closed: " + e.message()});
            return;
          }
          std::string line(
              boost::asio::buffers_begin(self->input.data()),
              boost::asio::buffers_begin(self->input.data()) + static_cast<std::ptrdiff_t>(n) - 1);
          self->input.consume(n);
          if (!line.empty() && line.front() == '{') {
            self->latest = std::move(line);
            ++self->frames;
            if (self->onFrame) self->onFrame(self->latest);
          } else if (line.rfind("error ", 0) == 0) {
            self->fail({Errc::Protocol, "bee frames: " + line});
            return;
          }
          self->read();
        });
  }

  io::RealtimeRunner& runner;
  std::string host;
  std::uint16_t port;
  tcp::socket socket;
  boost::asio::streambuf input;
  std::function<void(const std::string&)> onFrame;
  std::function<void(const Status&)> onError;
  std::string latest;
  std::uint64_t frames = 0;
  bool stopped = false;
  const std::string request = "frames on\n";
};

BeeFrameFeed::BeeFrameFeed(io::RealtimeRunner& runner, std::string host, std::uint16_t port)
    : impl_(std::make_shared<Impl>(runner, std::move(host), port)) {}

BeeFrameFeed::~BeeFrameFeed() {
  stop();
}

void BeeFrameFeed::start(std::function<void(const std::string&)> onFrame,
                         std::function<void(const Status&)> onError) {
  impl_->onFrame = std::move(onFrame);
  impl_->onError = std::move(onError);
  Status status;
  const auto endpoint = endpointOf(impl_->host, impl_->port, status);
  if (!endpoint) {
    impl_->fail(status);
    return;
  }
  impl_->socket.async_connect(*endpoint, [self = impl_](const boost::system::error_code& e) {
    if (self->stopped) return;
    if (e) {
      self->fail({Errc::IoError, "bee frames: cannot connect to " +
                                     endpointText(self->host, self->port) + ": " + e.message()});
      return;
    }
    boost::asio::async_write(self->socket, boost::asio::buffer(self->request),
                             [self](const boost::system::error_code& error, std::size_t) {
                               if (error)
                                 self->fail({Errc::Closed, "bee frames: " + error.message()});
                             });
    self->read();
  });
}

void BeeFrameFeed::stop() {
  impl_->stopped = true;
  impl_->onFrame = {};
  impl_->onError = {};
  boost::system::error_code ignored;
  impl_->socket.close(ignored);
}

const std::string& BeeFrameFeed::latest() const {
  return impl_->latest;
}

std::uint64_t BeeFrameFeed::frames() const {
  return impl_->frames;
}

}  // namespace director::beeserver

// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements bee_server.hpp: The bee's line protocol over TCP on the real-time runner.
#include "server/bee/bee_server.hpp"

#include <algorithm>
#include <array>
#include <deque>
#include <list>
#include <vector>

#include "core/text.hpp"
#include "io/asio.hpp"
#include "io/tcp.hpp"

namespace director::beeserver {

using boost::asio::ip::tcp;
using boost::system::error_code;

namespace {

/// Most bytes handed to one socket write: what is in flight cannot be
/// replaced by newer frames, so it is kept small.
constexpr std::size_t kWriteBatchBytes = 16 * 1024;
/// How long a closing connection's last reply may take to leave.
constexpr auto kCloseLinger = std::chrono::seconds(1);

struct Counters {
  std::uint64_t accepted = 0;
  std::uint64_t refusedFull = 0;
  std::uint64_t evicted = 0;
  std::uint64_t framesDropped = 0;
};

class Connection : public std::enable_shared_from_this<Connection> {
 public:
  /// What the connection asks of its server.
  struct Host {
    virtual ~Host() = default;
    /// On the first whole line: a reason to refuse (server full), or empty.
    virtual std::string admit(const Connection& c) = 0;
    virtual void closed(Connection& c) = 0;
  };

  Connection(tcp::socket socket, BeeService& service, const BeeServerConfig& config,
             Counters& counters, Host& host, std::uint64_t id)
      : socket_(std::move(socket)),
        service_(service),
        config_(config),
        counters_(counters),
        host_(&host),
        id_(id),
        lines_(config.maxLine),
        timer_(socket_.get_executor()) {}

  /// Starts reading. A newcomer that says nothing holds no memory and is
  /// bounded by the newcomers' budget alone (a client may connect long
  /// before its first command, as `director live`'s bee link does); once
  /// its first byte arrives it must finish the line within the timeout.
  void start() { read(); }
  /// Says why, then closes once that has been written.
  void refuse(const std::string& why) {
    if (!open_ || closeAfterWrite_) return;
    send("error " + why + "\n", false);
    closeSoon();
  }

  [[nodiscard]] std::uint64_t id() const { return id_; }
  [[nodiscard]] bool open() const { return open_; }
  [[nodiscard]] bool newcomer() const { return open_ && !confirmed_ && !closeAfterWrite_; }
  [[nodiscard]] bool confirmed() const { return open_ && confirmed_; }
  [[nodiscard]] bool wantsFrames() const {
    return open_ && state_.frames && !state_.closing && !closeAfterWrite_;
  }

  /// One animation frame: replaces the oldest waiting frames when the
  /// client's output (ours and the kernel's) would pass frameBacklogBytes.
  void frame(const std::string& json) {
    const std::size_t size = json.size() + 1;
    while (pending() + size > config_.frameBacklogBytes) {
      auto oldest =
          std::find_if(queue_.begin(), queue_.end(), [](const Item& i) { return i.frame; });
      if (oldest == queue_.end()) {
        ++counters_.framesDropped;  // nothing to replace: the newest waits for the next frame
        return;
      }
      queuedBytes_ -= oldest->text.size();
      queue_.erase(oldest);
      ++counters_.framesDropped;
    }
    send(json + "\n", true);
  }

  void close() {
    if (!open_) return;
    open_ = false;
    error_code ignored;
    timer_.cancel();
    socket_.shutdown(tcp::socket::shutdown_both, ignored);
    socket_.close(ignored);
    queue_.clear();
    queuedBytes_ = 0;
    lines_.shrink();
    if (host_) std::exchange(host_, nullptr)->closed(*this);
  }

 private:
  struct Item {
    std::string text;
    bool frame = false;
  };

  /// Closes once the output is written, or after kCloseLinger regardless
  /// (a client that does not read its last reply).
  void closeSoon() {
    closeAfterWrite_ = true;
    timer_.expires_after(kCloseLinger);
    timer_.async_wait([self = shared_from_this()](const error_code& e) {
      if (!e) self->close();
    });
    if (!writing_) write();
  }

  static std::chrono::steady_clock::duration toSteadyDuration(Duration d) {
    return std::chrono::duration_cast<std::chrono::steady_clock::duration>(d);
  }

  /// Output waiting: queued, in flight and in the kernel's send queue.
  [[nodiscard]] std::size_t pending() {
    return queuedBytes_ + inFlightBytes_ + io::kernelSendQueue(socket_);
  }

  void read() {
    if (reading_ || !open_ || closeAfterWrite_) return;
    reading_ = true;
    socket_.async_read_some(boost::asio::buffer(chunk_),
                            [self = shared_from_this()](const error_code& error, std::size_t n) {
                              self->onRead(error, n);
                            });
  }

  void onRead(const error_code& error, std::size_t n) {
    reading_ = false;
    if (!open_) return;
    if (error) {
      close();
      return;
    }
    if (!confirmed_ && !firstByteSeen_) {
      firstByteSeen_ = true;
      timer_.expires_after(toSteadyDuration(config_.firstLineTimeout));
      timer_.async_wait([self = shared_from_this()](const error_code& e) {
        if (e || !self->newcomer()) return;
        ++self->counters_.evicted;
        self->refuse("no whole line within " + formatDuration(self->config_.firstLineTimeout) +
                     " of its first byte");
      });
    }
    lines_.feed(std::string_view(chunk_.data(), n));
    serve();
  }

  /// Handles the lines read so far, linesPerTurn at a time (then yields to
  /// other connections and the animation), while the replies waiting stay
  /// under replyBacklogBytes; then reads on.
  void serve() {
    serveQueued_ = false;
    if (!open_ || closeAfterWrite_) return;
    std::string line;
    for (std::size_t handled = 0;; ++handled) {
      // Paused only behind a write in flight, whose completion resumes it.
      if (writing_ && pending() >= config_.replyBacklogBytes) {
        paused_ = true;
        return;
      }
      if (handled == config_.linesPerTurn) {
        serveQueued_ = true;
        boost::asio::post(socket_.get_executor(), [self = shared_from_this()] { self->serve(); });
        return;
      }
      const auto step = lines_.next(line);
      if (step == text::LineSplitter::Step::NeedMore) break;
      if (step == text::LineSplitter::Step::TooLong) {
        refuse("line too long (more than " + std::to_string(config_.maxLine) + " bytes)");
        return;
      }
      if (!confirmed_) {
        if (host_) {
          if (const std::string refusal = host_->admit(*this); !refusal.empty()) {
            ++counters_.refusedFull;
            refuse(refusal);
            return;
          }
        }
        confirmed_ = true;
        timer_.cancel();
      }
      if (auto reply = service_.handle(line, state_)) send(*reply + "\n", false);
      if (state_.closing) {  // quit: the reply, then close
        closeSoon();
        return;
      }
    }
    read();
  }

  void send(std::string text, bool frame) {
    queuedBytes_ += text.size();
    queue_.push_back({std::move(text), frame});
    if (!writing_) write();
  }

  void write() {
    if (!open_) return;
    if (queue_.empty()) {
      writing_ = false;
      if (closeAfterWrite_) close();
      return;
    }
    inFlight_.clear();
    buffers_.clear();
    inFlightBytes_ = 0;
    while (!queue_.empty() &&
           (inFlight_.empty() || inFlightBytes_ + queue_.front().text.size() <= kWriteBatchBytes)) {
      inFlightBytes_ += queue_.front().text.size();
      queuedBytes_ -= queue_.front().text.size();
      inFlight_.push_back(std::move(queue_.front().text));
      queue_.pop_front();
    }
    for (const auto& t : inFlight_) buffers_.emplace_back(boost::asio::buffer(t));
    writing_ = true;
    boost::asio::async_write(socket_, buffers_,
                             [self = shared_from_this()](const error_code& error, std::size_t) {
                               self->onWritten(error);
                             });
  }

  void onWritten(const error_code& error) {
    writing_ = false;
    inFlight_.clear();
    inFlightBytes_ = 0;
    if (!open_) return;
    if (error) {
      close();
      return;
    }
    write();
    if (paused_ && !serveQueued_ && open_ &&
        (!writing_ || pending() < config_.replyBacklogBytes / 2)) {
      paused_ = false;
      serve();
    }
  }

  tcp::socket socket_;
  BeeService& service_;
  const BeeServerConfig& config_;
  Counters& counters_;
  Host* host_;
  std::uint64_t id_;
  text::LineSplitter lines_;
  boost::asio::steady_timer timer_;  ///< the first-line timeout, then the close linger
  std::array<char, 16 * 1024> chunk_{};
  ClientState state_;
  std::deque<Item> queue_;
  std::size_t queuedBytes_ = 0;
  std::vector<std::string> inFlight_;
  std::vector<boost::asio::const_buffer> buffers_;
  std::size_t inFlightBytes_ = 0;
  bool open_ = true;
  bool reading_ = false;
  bool writing_ = false;
  bool paused_ = false;
  bool serveQueued_ = false;
  bool confirmed_ = false;
  bool firstByteSeen_ = false;  ///< the first-line timer runs from the first byte
  bool closeAfterWrite_ = false;
};

}  // namespace

struct BeeServer::Impl final : Connection::Host {
  Impl(io::RealtimeRunner& r, BeeService& s, BeeServerConfig c)
      : runner(r), service(s), config(std::move(c)), acceptor(r.context()), retry(r.context()) {}

  void accept() {
    acceptor.async_accept(
        [this, alive = std::weak_ptr<int>(alive)](const error_code& error, tcp::socket socket) {
          if (alive.expired() || !acceptor.is_open()) return;
          if (error) {
            // E.g. out of file descriptors: try again shortly rather than spin.
            retry.expires_after(std::chrono::milliseconds(100));
            retry.async_wait([this, alive](const error_code& e) {
              if (!e && !alive.expired() && acceptor.is_open()) accept();
            });
            return;
          }
          onAccepted(std::move(socket));
          accept();
        });
  }

  void onAccepted(tcp::socket socket) {
    ++counters.accepted;
    error_code ignored;
    socket.set_option(tcp::no_delay(true), ignored);
    if (config.sendBufferBytes > 0) {
      socket.set_option(boost::asio::socket_base::send_buffer_size(config.sendBufferBytes),
                        ignored);
    }
    std::size_t confirmed = 0;
    std::size_t closing = 0;
    for (const auto& c : connections) {
      confirmed += c->confirmed() ? 1 : 0;
      closing += c->open() && !c->confirmed() && !c->newcomer() ? 1 : 0;
    }
    if (confirmed >= config.maxClients && closing >= config.maxClients) {
      ++counters.refusedFull;  // a flood: no room even to say why
      socket.close(ignored);
      return;
    }
    auto c =
        std::make_shared<Connection>(std::move(socket), service, config, counters, *this, nextId++);
    connections.push_back(c);
    if (confirmed >= config.maxClients) {
      ++counters.refusedFull;
      c->refuse(fullReason());
      return;
    }
    // The newcomer budget: the oldest newcomer makes room for this one.
    std::size_t newcomers = 0;
    std::shared_ptr<Connection> oldest;
    for (const auto& other : connections) {
      if (other == c || !other->newcomer()) continue;
      ++newcomers;
      if (!oldest) oldest = other;
    }
    if (newcomers >= config.maxNewcomers && oldest) {
      ++counters.evicted;
      oldest->refuse("closed before its first line to make room for a newer connection: at most " +
                     std::to_string(config.maxNewcomers) +
                     " connections may wait to send a line at once");
    }
    c->start();
  }

  [[nodiscard]] std::string fullReason() const {
    return "server full: it serves at most " + std::to_string(config.maxClients) + " clients";
  }

  std::string admit(const Connection& c) override {
    std::size_t confirmed = 0;
    for (const auto& other : connections) confirmed += other.get() != &c && other->confirmed();
    return confirmed >= config.maxClients ? fullReason() : std::string();
  }

  void closed(Connection& c) override {
    // Not erased here: the connection may be inside one of its handlers.
    boost::asio::post(runner.context(), [this, alive = std::weak_ptr<int>(alive), id = c.id()] {
      if (alive.expired()) return;
      connections.remove_if([id](const std::shared_ptr<Connection>& x) { return x->id() == id; });
    });
  }

  io::RealtimeRunner& runner;
  BeeService& service;
  BeeServerConfig config;
  tcp::acceptor acceptor;
  boost::asio::steady_timer retry;
  std::list<std::shared_ptr<Connection>> connections;
  Counters counters;
  std::uint64_t nextId = 1;
  std::shared_ptr<int> alive = std::make_shared<int>(0);
};

BeeServer::BeeServer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

BeeServer::~BeeServer() {
  close();
}

std::unique_ptr<BeeServer> BeeServer::listen(io::RealtimeRunner& runner, BeeService& service,
                                             const BeeServerConfig& config, Status& status) {
  auto impl = std::make_unique<Impl>(runner, service, config);
  status = io::listenOn(impl->acceptor, config.host, config.port, config.allowRemote,
                        "the bee (whoever connects commands it and reads its frames)",
                        config.receiveBufferBytes);
  if (!status) return nullptr;
  Impl* raw = impl.get();
  service.setFrameSink([raw](const creatures::AnimationFrame&, const std::string& json) {
    for (const auto& c : raw->connections) {
      if (c->wantsFrames()) c->frame(json);
    }
  });
  raw->accept();
  return std::unique_ptr<BeeServer>(new BeeServer(std::move(impl)));
}

std::uint16_t BeeServer::port() const {
  error_code error;
  const auto ep = impl_->acceptor.local_endpoint(error);
  return error ? 0 : ep.port();
}

std::string BeeServer::address() const {
  error_code error;
  const auto ep = impl_->acceptor.local_endpoint(error);
  return error ? std::string() : ep.address().to_string() + ":" + std::to_string(ep.port());
}

std::size_t BeeServer::clients() const {
  return stats().clients;
}

std::uint64_t BeeServer::framesDropped() const {
  return impl_->counters.framesDropped;
}

BeeServerStats BeeServer::stats() const {
  BeeServerStats s;
  s.accepted = impl_->counters.accepted;
  s.refusedFull = impl_->counters.refusedFull;
  s.evicted = impl_->counters.evicted;
  s.framesDropped = impl_->counters.framesDropped;
  for (const auto& c : impl_->connections) {
    s.clients += c->open() ? 1 : 0;
    s.newcomers += c->newcomer() ? 1 : 0;
  }
  return s;
}

void BeeServer::close() {
  if (!impl_) return;
  impl_->service.setFrameSink({});
  error_code ignored;
  impl_->acceptor.close(ignored);
  impl_->retry.cancel();
  const auto open = impl_->connections;  // close() posts their removal
  for (const auto& c : open) c->close();
  impl_->connections.clear();
}

}  // namespace director::beeserver

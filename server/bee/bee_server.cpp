// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements bee_server.hpp: The bee's line protocol over TCP on the real-time runner.
#include "server/bee/bee_server.hpp"

#include <deque>
#include <list>

#include "io/asio.hpp"

namespace director::beeserver {

using boost::asio::ip::tcp;

namespace {

class Connection : public std::enable_shared_from_this<Connection> {
 public:
  Connection(tcp::socket socket, BeeService& service, std::uint64_t& dropped)
      : socket_(std::move(socket)), service_(service), dropped_(dropped), input_(kMaxLine) {}

  void start() { read(); }
  [[nodiscard]] bool open() const { return socket_.is_open(); }
  [[nodiscard]] bool wantsFrames() const { return state_.frames && !state_.closing; }

  void frame(const std::string& json) {
    if (backlog_ > kMaxFrameBacklog) {
      ++dropped_;
      return;
    }
    send(json + "\n");
  }

  void close() {
    boost::system::error_code ignored;
    socket_.shutdown(tcp::socket::shutdown_both, ignored);
    socket_.close(ignored);
  }

 private:
  void read() {
    boost::asio::async_read_until(
        socket_, input_, '\n',
        [self = shared_from_this()](const boost::system::error_code& error, std::size_t n) {
          self->onRead(error, n);
        });
  }

  void onRead(const boost::system::error_code& error, std::size_t n) {
    if (error == boost::asio::error::not_found) {  // the line outgrew kMaxLine
      closeAfterWrite_ = true;
      send("error line too long (more than " + std::to_string(kMaxLine) + " bytes)\n");
      return;
    }
    if (error) {
      close();
      return;
    }
    std::string line(
        boost::asio::buffers_begin(input_.data()),
        boost::asio::buffers_begin(input_.data()) + static_cast<std::ptrdiff_t>(n) - 1);
    input_.consume(n);
    if (auto reply = service_.handle(line, state_)) send(*reply + "\n");
    if (state_.closing) {
      closeAfterWrite_ = true;
      if (!writing_) close();
      return;
    }
    read();
  }

  void send(std::string text) {
    backlog_ += text.size();
    queue_.push_back(std::move(text));
    if (!writing_) write();
  }

  void write() {
    if (queue_.empty()) {
      writing_ = false;
      if (closeAfterWrite_) close();
      return;
    }
    writing_ = true;
    boost::asio::async_write(
        socket_, boost::asio::buffer(queue_.front()),
        [self = shared_from_this()](const boost::system::error_code& error, std::size_t) {
          self->backlog_ -= self->queue_.front().size();
          self->queue_.pop_front();
          if (error) {
            self->queue_.clear();
            self->writing_ = false;
            self->close();
            return;
          }
          self->write();
        });
  }

  tcp::socket socket_;
  BeeService& service_;
  std::uint64_t& dropped_;
  boost::asio::streambuf input_;
  ClientState state_;
  std::deque<std::string> queue_;
  std::size_t backlog_ = 0;
  bool writing_ = false;
  bool closeAfterWrite_ = false;
};

}  // namespace

struct BeeServer::Impl {
  Impl(io::RealtimeRunner& r, BeeService& s, tcp::acceptor a)
      : runner(r), service(s), acceptor(std::move(a)) {}

  void accept() {
    acceptor.async_accept([this, alive = std::weak_ptr<int>(alive)](
                              const boost::system::error_code& error, tcp::socket socket) {
      if (alive.expired() || !acceptor.is_open()) return;
      if (!error) {
        boost::system::error_code ignored;
        socket.set_option(tcp::no_delay(true), ignored);
        auto c = std::make_shared<Connection>(std::move(socket), service, dropped);
        connections.push_back(c);
        c->start();
      }
      accept();
    });
  }

  void prune() {
    connections.remove_if([](const std::weak_ptr<Connection>& w) {
      const auto c = w.lock();
      return !c || !c->open();
    });
  }

  io::RealtimeRunner& runner;
  BeeService& service;
  tcp::acceptor acceptor;
  std::list<std::weak_ptr<Connection>> connections;
  std::uint64_t dropped = 0;
  std::shared_ptr<int> alive = std::make_shared<int>(0);
};

BeeServer::BeeServer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

BeeServer::~BeeServer() {
  close();
}

std::unique_ptr<BeeServer> BeeServer::listen(io::RealtimeRunner& runner, BeeService& service,
                                             const std::string& host, std::uint16_t port,
                                             Status& status) {
  boost::system::error_code error;
  const auto address = boost::asio::ip::make_address(host, error);
  if (error) {
    status = {Errc::InvalidArgument, "bee: '" + host + "' is not an IP address"};
    return nullptr;
  }
  tcp::acceptor acceptor(runner.context());
  const tcp::endpoint endpoint(address, port);
  acceptor.open(endpoint.protocol(), error);
  if (!error) acceptor.set_option(tcp::acceptor::reuse_address(true), error);
  if (!error) acceptor.bind(endpoint, error);
  if (!error) acceptor.listen(boost::asio::socket_base::max_listen_connections, error);
  if (error) {
    status = {Errc::IoError, "bee: cannot listen on " + host + ":" + std::to_string(port) + ": " +
                                 error.message()};
    return nullptr;
  }
  auto impl = std::make_unique<Impl>(runner, service, std::move(acceptor));
  Impl* raw = impl.get();
  service.setFrameSink([raw](const creatures::AnimationFrame&, const std::string& json) {
    raw->prune();
    for (const auto& w : raw->connections) {
      if (const auto c = w.lock(); c && c->wantsFrames()) c->frame(json);
    }
  });
  raw->accept();
  status = Status::ok();
  return std::unique_ptr<BeeServer>(new BeeServer(std::move(impl)));
}

std::uint16_t BeeServer::port() const {
  boost::system::error_code error;
  const auto ep = impl_->acceptor.local_endpoint(error);
  return error ? 0 : ep.port();
}

std::string BeeServer::address() const {
  boost::system::error_code error;
  const auto ep = impl_->acceptor.local_endpoint(error);
  return error ? std::string() : ep.address().to_string() + ":" + std::to_string(ep.port());
}

std::size_t BeeServer::clients() const {
  impl_->prune();
  return impl_->connections.size();
}

std::uint64_t BeeServer::framesDropped() const {
  return impl_->dropped;
}

void BeeServer::close() {
  if (!impl_) return;
  impl_->service.setFrameSink({});
  boost::system::error_code ignored;
  impl_->acceptor.close(ignored);
  for (const auto& w : impl_->connections) {
    if (const auto c = w.lock()) c->close();
  }
  impl_->connections.clear();
}

}  // namespace director::beeserver

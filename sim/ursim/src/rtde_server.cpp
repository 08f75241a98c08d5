// SPDX-License-Identifier: MIT
// RtdeServer: non-blocking RTDE listener and clients, driven by the simulator's cycle.
#include "petmoco/ursim/rtde_server.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "petmoco/error.hpp"

namespace petmoco::ursim {

struct RtdeServer::Client {
  int fd = -1;
  std::unique_ptr<RtdeSession> session;
  bool closed = false;
  ~Client() {
    if (fd >= 0) ::close(fd);
  }
  void flush(std::size_t max_output) {
    std::vector<std::uint8_t>& out = session->output();
    std::size_t sent = 0;
    while (sent < out.size() && !closed) {
      const ssize_t k =
          ::send(fd, out.data() + sent, out.size() - sent, MSG_NOSIGNAL | MSG_DONTWAIT);
      if (k > 0) {
        sent += static_cast<std::size_t>(k);
        continue;
      }
      if (k < 0 && errno == EINTR) continue;
      if (k < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) break;
      closed = true;
    }
    out.erase(out.begin(), out.begin() + static_cast<long>(sent));
    if (out.size() > max_output) closed = true;
  }
};

RtdeServer::RtdeServer(RtdeServerConfig config) : config_(std::move(config)) {}

RtdeServer::~RtdeServer() {
  clients_.clear();
  if (listen_fd_ >= 0) ::close(listen_fd_);
}

void RtdeServer::listen() {
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd < 0) throw NetworkError(std::string("ursim: socket: ") + std::strerror(errno));
  const int one = 1;
  ::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(config_.port);
  if (::inet_pton(AF_INET, config_.bind_address.c_str(), &a.sin_addr) != 1) {
    ::close(fd);
    throw NetworkError("ursim: not an IPv4 address: '" + config_.bind_address + "'");
  }
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0 || ::listen(fd, 8) != 0) {
    const int e = errno;
    ::close(fd);
    throw NetworkError("ursim: cannot listen on " + config_.bind_address + ":" +
                       std::to_string(config_.port) + " (RTDE): " + std::strerror(e));
  }
  socklen_t len = sizeof a;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
  port_ = ntohs(a.sin_port);
  listen_fd_ = fd;
}

void RtdeServer::beforeStep(UrController& controller) {
  if (listen_fd_ < 0) return;
  for (int i = 0; i < 64; ++i) {
    const int c = ::accept4(listen_fd_, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
    if (c < 0) break;
    if (clients_.size() >= config_.max_clients) {
      ::close(c);
      ++refused_;
      continue;
    }
    const int one = 1;
    ::setsockopt(c, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
    auto cl = std::make_unique<Client>();
    cl->fd = c;
    cl->session = std::make_unique<RtdeSession>(controller, &ownership_);
    clients_.push_back(std::move(cl));
    ++accepted_;
  }
  for (auto& cl : clients_) {
    std::uint8_t buf[8192];
    for (int reads = 0; reads < 8 && !cl->closed; ++reads) {
      const ssize_t k = ::recv(cl->fd, buf, sizeof buf, MSG_DONTWAIT);
      if (k > 0) {
        cl->session->receive(buf, static_cast<std::size_t>(k),
                             std::numeric_limits<double>::quiet_NaN());
        if (cl->session->broken()) cl->closed = true;
        continue;
      }
      if (k == 0 || (errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR)) cl->closed = true;
      break;
    }
    cl->flush(config_.max_output);
  }
}

void RtdeServer::afterStep(UrController& /*controller*/) {
  for (auto& cl : clients_) {
    if (cl->closed) continue;
    const std::uint64_t before = cl->session->stats().data_packages_out;
    cl->session->onCycle();
    packages_ += cl->session->stats().data_packages_out - before;
    cl->flush(config_.max_output);
  }
  for (std::size_t i = 0; i < clients_.size();) {
    if (clients_[i]->closed) {
      clients_.erase(clients_.begin() + static_cast<long>(i));
    } else {
      ++i;
    }
  }
}

}  // namespace petmoco::ursim

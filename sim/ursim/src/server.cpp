// SPDX-License-Identifier: MIT
// UrSimServer: non-blocking listeners and clients, one packet a cycle, script lines, dashboard.
#include "petmoco/ursim/server.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <memory>
#include <vector>

#include "petmoco/error.hpp"
#include "petmoco/rt/periodic_task.hpp"

namespace petmoco::ursim {
namespace {

using Clock = std::chrono::steady_clock;

/// CPU time of the calling thread (ns).
std::int64_t threadCpuNs() noexcept {
  timespec ts{};
  ::clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}

int listenOn(const std::string& address, std::uint16_t port, std::uint16_t& bound) {
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd < 0) throw NetworkError(std::string("ursim: socket: ") + std::strerror(errno));
  const int one = 1;
  ::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(port);
  if (::inet_pton(AF_INET, address.c_str(), &a.sin_addr) != 1) {
    ::close(fd);
    throw NetworkError("ursim: not an IPv4 address: '" + address + "'");
  }
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0 ||
      ::listen(fd, SOMAXCONN) != 0) {
    const int e = errno;
    ::close(fd);
    throw NetworkError("ursim: cannot listen on " + address + ":" + std::to_string(port) + ": " +
                       std::strerror(e));
  }
  socklen_t len = sizeof a;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
  bound = ntohs(a.sin_port);
  return fd;
}

}  // namespace

struct UrSimServer::Client {
  int fd = -1;
  bool dashboard = false;
  std::vector<char> in;  // received and not yet handled: [in_head, in.size())
  std::size_t in_head = 0;
  std::string line;               // the line being assembled (at most max_line_bytes)
  bool discarding = false;        // inside an over-long line: drop up to its newline
  std::vector<std::uint8_t> out;  // bytes not yet written: [out_head, out.size())
  std::size_t out_head = 0;
  std::size_t max_out = 1u << 20;
  Clock::time_point hold_until{};
  std::uint64_t sent = 0;          // packets handed to this client
  std::vector<std::uint8_t> pair;  // coalesce: the packet waiting for its partner
  bool closed = false;
  bool input_ended = false;  // the peer closed its side: its complete lines are still handled

  ~Client() {
    if (fd >= 0) ::close(fd);
  }
  void write(const std::uint8_t* p, std::size_t n) {
    out.insert(out.end(), p, p + n);
    flush();
  }
  void flush() {
    while (out_head < out.size() && !closed) {
      const ssize_t k =
          ::send(fd, out.data() + out_head, out.size() - out_head, MSG_NOSIGNAL | MSG_DONTWAIT);
      if (k > 0) {
        out_head += static_cast<std::size_t>(k);
        continue;
      }
      if (k < 0 && errno == EINTR) continue;
      if (k < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) break;
      closed = true;
    }
    // Drop what was written: all of it, or (rarely) the front once it is the larger half, so
    // that the cost stays linear in the bytes sent.
    if (out_head == out.size()) {
      out.clear();
      out_head = 0;
    } else if (out_head * 2 > out.size()) {
      out.erase(out.begin(), out.begin() + static_cast<long>(out_head));
      out_head = 0;
    }
    if (out.size() - out_head > max_out) closed = true;  // a client that stopped reading
  }
};

UrSimServer::UrSimServer(ServerConfig config)
    : config_(std::move(config)), controller_(config_.controller) {}

UrSimServer::~UrSimServer() { stop(); }

void UrSimServer::start() {
  if (running_) return;
  rt_listen_ = listenOn(config_.bind_address, config_.rt_port, rt_port_);
  try {
    dash_listen_ = listenOn(config_.bind_address, config_.dashboard_port, dashboard_port_);
  } catch (...) {
    ::close(rt_listen_);
    rt_listen_ = -1;
    throw;
  }
  running_ = true;
  thread_ = std::thread([this] { loop(); });
}

void UrSimServer::stop() noexcept {
  if (!running_.exchange(false)) return;
  if (thread_.joinable()) thread_.join();
  if (rt_listen_ >= 0) ::close(rt_listen_);
  if (dash_listen_ >= 0) ::close(dash_listen_);
  rt_listen_ = dash_listen_ = -1;
}

void UrSimServer::withController(const std::function<void(UrController&)>& fn) {
  std::lock_guard<std::mutex> lock(mutex_);
  fn(controller_);
}

void UrSimServer::acceptClients(int listen_fd, bool dashboard,
                                std::vector<std::unique_ptr<Client>>& clients) {
  const ServerLimits& lim = config_.limits;
  std::size_t count = 0;
  for (const auto& cl : clients) count += cl->dashboard == dashboard ? 1 : 0;
  const std::size_t limit = dashboard ? lim.max_dashboard_clients : lim.max_rt_clients;
  for (std::size_t i = 0; i < lim.max_accepts_per_cycle; ++i) {
    const int c = ::accept4(listen_fd, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
    if (c < 0) break;
    if (count >= limit) {
      ::close(c);  // over the limit: the client sees the connection closed
      ++clients_refused_;
      continue;
    }
    const int one = 1;
    ::setsockopt(c, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
    auto cl = std::make_unique<Client>();
    cl->fd = c;
    cl->dashboard = dashboard;
    cl->max_out = lim.max_output_buffer;
    if (dashboard) {
      const char* hello = "Connected: Universal Robots Dashboard Server\n";
      cl->write(reinterpret_cast<const std::uint8_t*>(hello), std::strlen(hello));
    }
    clients.push_back(std::move(cl));
    ++count;
    ++clients_accepted_;
  }
}

void UrSimServer::readInput(Client& cl) {
  const ServerLimits& lim = config_.limits;
  char buf[4096];
  std::size_t budget = lim.max_read_bytes_per_cycle;
  while (budget > 0 && !cl.closed && !cl.input_ended) {
    if (cl.in_head == cl.in.size()) {
      cl.in.clear();
      cl.in_head = 0;
    }
    const std::size_t held = cl.in.size() - cl.in_head;
    if (held >= lim.max_input_buffer) break;  // the kernel holds the rest (TCP flow control)
    const std::size_t want = std::min({budget, lim.max_input_buffer - held, sizeof buf});
    const ssize_t k = ::recv(cl.fd, buf, want, MSG_DONTWAIT);
    if (k > 0) {
      if (cl.in_head > 0 && cl.in_head * 2 > cl.in.size()) {
        cl.in.erase(cl.in.begin(), cl.in.begin() + static_cast<long>(cl.in_head));
        cl.in_head = 0;
      }
      cl.in.insert(cl.in.end(), buf, buf + k);
      budget -= static_cast<std::size_t>(k);
      continue;
    }
    if (k < 0 && errno == EINTR) continue;
    if (k == 0) {
      cl.input_ended = true;  // a script sent and the socket closed: run what was sent
    } else if (errno != EAGAIN && errno != EWOULDBLOCK) {
      cl.closed = true;
    }
    break;
  }
}

void UrSimServer::handleLines(Client& cl) {
  const ServerLimits& lim = config_.limits;
  std::size_t lines = 0;
  while (lines < lim.max_lines_per_cycle && cl.in_head < cl.in.size() && !cl.closed) {
    const char* begin = cl.in.data() + cl.in_head;
    const std::size_t avail = cl.in.size() - cl.in_head;
    const auto* nl = static_cast<const char*>(std::memchr(begin, '\n', avail));
    const std::size_t seg = nl != nullptr ? static_cast<std::size_t>(nl - begin) : avail;
    if (!cl.discarding) {
      if (cl.line.size() + seg > lim.max_line_bytes) {
        // Report once, with the start of the line, then drop the rest up to its newline.
        cl.line.append(begin, std::min(seg, std::size_t{64}));
        cl.discarding = true;
        ++lines_too_long_;
        const std::string why =
            "line longer than " + std::to_string(lim.max_line_bytes) + " bytes, dropped";
        if (cl.dashboard) {
          const std::string reply = "error: " + why + "\n";
          cl.write(reinterpret_cast<const std::uint8_t*>(reply.data()), reply.size());
        } else {
          controller_.rejectLine(cl.line, why);
        }
        cl.line.clear();
      } else {
        cl.line.append(begin, seg);
      }
    }
    cl.in_head += seg;
    if (nl == nullptr) break;  // a partial line: wait for the rest
    ++cl.in_head;              // the newline
    ++lines;
    if (cl.discarding) {
      cl.discarding = false;
      continue;
    }
    if (cl.dashboard) {
      const std::string reply = controller_.dashboard(cl.line) + "\n";
      cl.write(reinterpret_cast<const std::uint8_t*>(reply.data()), reply.size());
      if (cl.line == "quit") cl.closed = true;
    } else {
      controller_.submitScript(cl.line);
    }
    cl.line.clear();
  }
  // Once the peer has closed its side and every complete line it sent is handled (a partial last
  // line without its newline is dropped, as a controller would), the connection is closed.
  if (cl.input_ended &&
      (cl.in_head == cl.in.size() ||
       std::memchr(cl.in.data() + cl.in_head, '\n', cl.in.size() - cl.in_head) == nullptr)) {
    cl.closed = true;
  }
}

void UrSimServer::loop() {
  if (config_.realtime_priority > 0) {
    realtime_ = rt::tryRealtimePriority(config_.realtime_priority);
  }
  std::vector<std::unique_ptr<Client>> clients;
  const auto period = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(config_.controller.period_s));
  const Faults& f = config_.faults;
  auto next = Clock::now();
  std::vector<std::uint8_t> packet(ur::kMaxRtPacketSize);
  const std::uint8_t garbage[7] = {0x3f, 0xe8, 0x00, 0x00, 0x12, 0x04, 0x14};
  while (running_) {
    next += period;
    std::this_thread::sleep_until(next);
    const auto now = Clock::now();
    if (now - next > 50 * period) next = now;  // we were suspended: do not burst
    const std::int64_t cpu0 = threadCpuNs();

    // New clients, within the limits. Every step below is bounded per client and cycle.
    acceptClients(rt_listen_, false, clients);
    acceptClients(dash_listen_, true, clients);

    std::lock_guard<std::mutex> lock(mutex_);
    // Input lines: scripts on the real-time port, commands on the dashboard.
    for (auto& cl : clients) {
      readInput(*cl);
      handleLines(*cl);
    }

    for (CycleService* s : services_) s->beforeStep(controller_);
    controller_.step();
    for (CycleService* s : services_) s->afterStep(controller_);
    const std::size_t n = controller_.packet(packet.data(), packet.size());
    for (auto& cl : clients) {
      if (cl->dashboard || cl->closed) continue;
      const std::uint64_t k = ++cl->sent;
      if (f.drop_every != 0 && k % f.drop_every == 0) continue;
      if (f.late_every != 0 && k % f.late_every == 0) {
        cl->hold_until = now + std::chrono::duration_cast<Clock::duration>(
                                   std::chrono::duration<double>(f.late_s));
      }
      if (f.garbage_every != 0 && k % f.garbage_every == 0) {
        cl->out.insert(cl->out.end(), garbage, garbage + sizeof garbage);
      }
      if (f.coalesce && cl->pair.empty()) {
        cl->pair.assign(packet.begin(), packet.begin() + static_cast<long>(n));
        continue;
      }
      if (!cl->pair.empty()) {
        cl->out.insert(cl->out.end(), cl->pair.begin(), cl->pair.end());
        cl->pair.clear();
      }
      const bool hold = Clock::now() < cl->hold_until;
      if (f.split && !hold) {
        cl->out.insert(cl->out.end(), packet.begin(), packet.begin() + 1);
        cl->flush();
        std::this_thread::sleep_for(std::chrono::microseconds(300));
        cl->out.insert(cl->out.end(), packet.begin() + 1,
                       packet.begin() + static_cast<long>(n / 2));
        cl->flush();
        std::this_thread::sleep_for(std::chrono::microseconds(300));
        cl->out.insert(cl->out.end(), packet.begin() + static_cast<long>(n / 2),
                       packet.begin() + static_cast<long>(n));
      } else {
        cl->out.insert(cl->out.end(), packet.begin(), packet.begin() + static_cast<long>(n));
      }
      if (!hold) cl->flush();
      ++packets_sent_;
      if (f.disconnect_after != 0 && k >= f.disconnect_after) {
        cl->flush();
        cl->closed = true;
      }
    }
    for (auto& cl : clients) {
      if (cl->dashboard && !cl->closed) cl->flush();
      if (!cl->dashboard && !cl->closed && Clock::now() >= cl->hold_until) cl->flush();
    }
    clients.erase(std::remove_if(clients.begin(), clients.end(),
                                 [](const std::unique_ptr<Client>& c) { return c->closed; }),
                  clients.end());
    if (Clock::now() - next > period) ++overruns_;
    const std::int64_t cpu = threadCpuNs() - cpu0;
    if (cpu > max_cycle_cpu_ns_.load()) max_cycle_cpu_ns_ = cpu;
    cycle_cpu_.record(cpu);  // mutex_ is held
  }
}

std::int64_t UrSimServer::cycleCpuQuantileNs(double q) {
  std::lock_guard<std::mutex> lock(mutex_);
  return cycle_cpu_.quantile(q);
}

void UrSimServer::resetCycleStats() {
  std::lock_guard<std::mutex> lock(mutex_);
  max_cycle_cpu_ns_ = 0;
  cycle_cpu_.reset();
}

}  // namespace petmoco::ursim

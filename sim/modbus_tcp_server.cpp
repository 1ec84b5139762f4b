// Modbus TCP server transport: MBAP framing (7-byte header with the PDU's length) over
// one thread per connection; the Modbus logic is serve_modbus_pdu().
// At most kMaxClients connections; a connection idle for kIdleTimeoutMs is closed, and
// when all are taken a new connection closes the one idle longest, so idle or forgotten
// clients can never lock the job's owner out (its link reconnects by itself).
#include <arpa/inet.h>
#include <fmt/format.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sys/socket.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <list>
#include <mutex>
#include <thread>

#include "sim/modbus_pdu.h"
#include "sim/server.h"
#include "sim/stop_pipe.h"

namespace cloudrp::sim {
namespace {

constexpr int kMaxClients = 64;
constexpr int kFrameTimeoutMs = 3000;  // a started frame must complete within this
constexpr int kIdleTimeoutMs = 60000;  // no request this long: the connection is closed

std::int64_t now_ms() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(
             std::chrono::steady_clock::now().time_since_epoch()).count();
}

class TcpServer final : public Server {
 public:
  TcpServer(const protocol::MachineUri& uri, protocol::RegisterDevice& device, FaultInjector& faults)
      : device_(device), faults_(faults) {
    addrinfo hints{};
    hints.ai_family = AF_INET;
    hints.ai_socktype = SOCK_STREAM;
    hints.ai_flags = AI_PASSIVE;
    addrinfo* res = nullptr;
    const std::string port = std::to_string(uri.port);
    if (const int rc = ::getaddrinfo(uri.host.c_str(), port.c_str(), &hints, &res); rc != 0)
      throw std::runtime_error(fmt::format("{}: cannot resolve: {}", uri.to_string(), gai_strerror(rc)));
    listen_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
    const int one = 1;
    ::setsockopt(listen_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
    const int rc = ::bind(listen_, res->ai_addr, res->ai_addrlen);
    const int err = errno;
    ::freeaddrinfo(res);
    if (rc != 0 || ::listen(listen_, 128) != 0) {
      ::close(listen_);
      throw std::runtime_error(fmt::format("{}: cannot listen: {}", uri.to_string(), std::strerror(err)));
    }
    sockaddr_in a{};
    socklen_t len = sizeof a;
    ::getsockname(listen_, reinterpret_cast<sockaddr*>(&a), &len);
    char ip[INET_ADDRSTRLEN] = {};
    ::inet_ntop(AF_INET, &a.sin_addr, ip, sizeof ip);
    address_ = fmt::format("tcp://{}:{}", ip, ntohs(a.sin_port));
    acceptor_ = std::thread([this] { accept_loop(); });
  }

  ~TcpServer() override {
    stop_.signal();
    acceptor_.join();
    {
      std::lock_guard lock(mu_);
      for (auto& c : clients_) ::shutdown(c.fd, SHUT_RDWR);
    }
    for (auto& c : clients_) c.thread.join();
    ::close(listen_);
  }

  std::string address() const override { return address_; }

 private:
  struct Client {
    int fd;
    std::thread thread;
    std::atomic<bool> done{false};
    std::atomic<std::int64_t> last_active_ms{0};  // last request (or the connect), steady ms
    bool evicted = false;
  };

  void reap() {
    std::lock_guard lock(mu_);
    for (auto it = clients_.begin(); it != clients_.end();) {
      if (it->done) {
        it->thread.join();
        it = clients_.erase(it);
      } else {
        ++it;
      }
    }
  }

  void accept_loop() {
    for (;;) {
      bool hup = false, timed_out = false;
      if (!stop_.wait_readable(listen_, 1000, &hup, &timed_out)) {
        if (timed_out) {
          reap();
          continue;
        }
        return;
      }
      const int fd = ::accept4(listen_, nullptr, nullptr, SOCK_CLOEXEC);
      if (fd < 0) continue;
      reap();
      std::lock_guard lock(mu_);
      if (static_cast<int>(clients_.size()) >= kMaxClients) {
        // Full: the connection idle longest makes room (its thread ends, reap() joins it).
        Client* idle = nullptr;
        for (auto& c : clients_)
          if (!c.done && !c.evicted && (!idle || c.last_active_ms < idle->last_active_ms)) idle = &c;
        if (!idle) {
          ::close(fd);
          continue;
        }
        idle->evicted = true;
        ::shutdown(idle->fd, SHUT_RDWR);
      }
      const int one = 1;
      ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
      Client& c = clients_.emplace_back();
      c.fd = fd;
      c.last_active_ms = now_ms();
      const std::uint64_t id = next_client_++;
      c.thread = std::thread([this, &c, id] {
        serve(c, id);
        device_.closed(id);
        ::close(c.fd);
        c.done = true;
      });
    }
  }

  // Read exactly n bytes before the deadline; false on EOF, error, timeout or stop.
  bool read_exact(int fd, std::uint8_t* p, std::size_t n,
                  std::chrono::steady_clock::time_point deadline) {
    while (n > 0) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
          deadline - std::chrono::steady_clock::now()).count();
      if (left <= 0) return false;
      bool hup = false;
      if (!stop_.wait_readable(fd, static_cast<int>(left), &hup)) return false;
      const ssize_t r = ::recv(fd, p, n, 0);
      if (r == 0) return false;
      if (r < 0) {
        if (errno == EINTR || errno == EAGAIN) continue;
        return false;
      }
      p += r;
      n -= static_cast<std::size_t>(r);
    }
    return true;
  }

  static bool send_all(int fd, const std::uint8_t* p, std::size_t n) {
    while (n > 0) {
      const ssize_t w = ::send(fd, p, n, MSG_NOSIGNAL);
      if (w < 0) {
        if (errno == EINTR) continue;
        return false;
      }
      p += w;
      n -= static_cast<std::size_t>(w);
    }
    return true;
  }

  void serve(Client& c, std::uint64_t client) {
    const int fd = c.fd;
    std::uint8_t head[7];
    std::uint8_t pdu[256];
    for (;;) {
      // An idle connection is closed after kIdleTimeoutMs; once a frame starts it must
      // complete within kFrameTimeoutMs.
      bool hup = false, timed_out = false;
      if (!stop_.wait_readable(fd, kIdleTimeoutMs, &hup, &timed_out)) return;
      c.last_active_ms = now_ms();
      const auto deadline =
          std::chrono::steady_clock::now() + std::chrono::milliseconds(kFrameTimeoutMs);
      if (!read_exact(fd, head, 7, deadline)) return;
      const unsigned pid = (head[2] << 8) | head[3];
      const unsigned len = (head[4] << 8) | head[5];
      if (pid != 0 || len < 2 || len > 254) return;  // not Modbus TCP: hang up on it
      if (!read_exact(fd, pdu, len - 1, deadline)) return;
      const std::vector<std::uint8_t> reply =
          serve_modbus_pdu(device_, client, std::span<const std::uint8_t>(pdu, len - 1));
      if (faults_.take_drop()) return;  // the link drops before the answer
      const std::size_t rlen = reply.size() + 1;
      std::vector<std::uint8_t> frame = {head[0], head[1], 0, 0,
                                         static_cast<std::uint8_t>(rlen >> 8),
                                         static_cast<std::uint8_t>(rlen), head[6]};
      frame.insert(frame.end(), reply.begin(), reply.end());
      if (faults_.corrupt_reply()) frame.front() ^= 0x5A;  // wrong transaction id
      if (!send_all(fd, frame.data(), frame.size())) return;
    }
  }

  protocol::RegisterDevice& device_;
  FaultInjector& faults_;
  int listen_ = -1;
  std::string address_;
  StopPipe stop_;
  std::thread acceptor_;
  std::mutex mu_;
  std::list<Client> clients_;
  std::uint64_t next_client_ = 1;
};

}  // namespace

std::unique_ptr<Server> start_modbus_tcp_server(const protocol::MachineUri& uri,
                                                protocol::RegisterDevice& device,
                                                FaultInjector& faults) {
  return std::make_unique<TcpServer>(uri, device, faults);
}

}  // namespace cloudrp::sim

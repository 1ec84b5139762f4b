// Serial line protocol server transport: bytes in, lines out. The sequencing rules
// (execute N only if last + 1, replay a repeat, ask for a resend otherwise) are
// protocol::serial_line::SerialLineDevice; this file only reads and writes the tty.
#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <thread>

#include "drivers/protocol/serial_line.h"
#include "drivers/serial_port.h"
#include "sim/server.h"
#include "sim/stop_pipe.h"

namespace cloudrp::sim {
namespace {

namespace sl = protocol::serial_line;
constexpr std::uint64_t kSerialClient = 1;

class SerialLineServer final : public Server {
 public:
  SerialLineServer(const protocol::MachineUri& uri, protocol::RegisterDevice& device,
                   FaultInjector& faults)
      : uri_(uri), faults_(faults), line_device_(device, kSerialClient) {
    std::string why;
    fd_ = drivers::open_serial_port(uri_.device, {uri_.baud, 'N', 8, 1}, &why);
    if (fd_ < 0) throw std::runtime_error(fmt::format("{}: cannot open: {}", uri_.to_string(), why));
    thread_ = std::thread([this] { loop(); });
  }
  ~SerialLineServer() override {
    stop_.signal();
    thread_.join();
    if (fd_ >= 0) ::close(fd_);
  }
  std::string address() const override { return uri_.to_string(); }

 private:
  void send(const std::string& line) {
    std::size_t done = 0;
    for (int spins = 0; done < line.size() && spins < 2000; ++spins) {
      const ssize_t w = ::write(fd_, line.data() + done, line.size() - done);
      if (w > 0) done += static_cast<std::size_t>(w);
      else if (w < 0 && errno != EAGAIN && errno != EINTR) return;
      else std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  }

  void loop() {
    auto deaf_until = std::chrono::steady_clock::now();
    char buf[512];
    while (!stop_.signalled()) {
      if (fd_ < 0) {
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
        fd_ = drivers::open_serial_port(uri_.device, {uri_.baud, 'N', 8, 1}, nullptr);
        assembler_.clear();
        continue;
      }
      bool hup = false;
      if (!stop_.wait_readable(fd_, -1, &hup)) continue;
      const ssize_t n = hup ? -1 : ::read(fd_, buf, sizeof buf);
      if (n < 0 && (errno == EAGAIN || errno == EINTR) && !hup) continue;
      if (n <= 0) {  // the other side of the line is gone: reopen
        ::close(fd_);
        fd_ = -1;
        continue;
      }
      assembler_.feed(std::span<const char>(buf, static_cast<std::size_t>(n)),
                      [&](std::string_view line, bool overlong) {
                        if (std::chrono::steady_clock::now() < deaf_until) return;
                        std::string reply = line_device_.handle_line(line, overlong);
                        if (faults_.take_drop()) {
                          deaf_until = std::chrono::steady_clock::now() +
                                       std::chrono::milliseconds(faults_.plan().drop_ms);
                          return;
                        }
                        if (reply.empty()) return;
                        if (faults_.corrupt_reply()) reply[1] ^= 0x20;
                        send(reply);
                      });
    }
  }

  protocol::MachineUri uri_;
  FaultInjector& faults_;
  sl::SerialLineDevice line_device_;
  sl::LineAssembler assembler_;
  int fd_ = -1;
  StopPipe stop_;
  std::thread thread_;
};

}  // namespace

std::unique_ptr<Server> start_serial_line_server(const protocol::MachineUri& uri,
                                                 protocol::RegisterDevice& device,
                                                 FaultInjector& faults) {
  return std::make_unique<SerialLineServer>(uri, device, faults);
}

}  // namespace cloudrp::sim

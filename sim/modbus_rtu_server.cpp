// Modbus RTU server transport: libmodbus receives and checks the frames (length by
// function code, CRC, slave address); the reply is framed here so that a fault can
// corrupt it. The Modbus logic is serve_modbus_pdu().
#include <fmt/format.h>
#include <modbus/modbus.h>

#include <cerrno>
#include <chrono>
#include <thread>

#include "sim/modbus_pdu.h"
#include "sim/server.h"
#include "sim/stop_pipe.h"

namespace cloudrp::sim {
namespace {

constexpr std::uint64_t kRtuClient = 1;  // one master per bus

class RtuServer final : public Server {
 public:
  RtuServer(const protocol::MachineUri& uri, protocol::RegisterDevice& device, FaultInjector& faults)
      : uri_(uri), device_(device), faults_(faults) {
    std::string why;
    if (!open(&why)) throw std::runtime_error(fmt::format("{}: cannot open: {}", uri_.to_string(), why));
    thread_ = std::thread([this] { loop(); });
  }
  ~RtuServer() override {
    stop_.signal();
    thread_.join();
    close();
  }
  std::string address() const override { return uri_.to_string(); }

 private:
  bool open(std::string* why) {
    ctx_ = modbus_new_rtu(uri_.device.c_str(), uri_.baud, uri_.parity, uri_.data_bits,
                          uri_.stop_bits);
    if (!ctx_) {
      *why = modbus_strerror(errno);
      return false;
    }
    modbus_set_slave(ctx_, uri_.slave);
    modbus_set_byte_timeout(ctx_, 0, 300000);  // a frame's bytes arrive within 300 ms
    if (modbus_connect(ctx_) != 0) {
      *why = modbus_strerror(errno);
      modbus_free(ctx_);
      ctx_ = nullptr;
      return false;
    }
    return true;
  }
  void close() {
    if (!ctx_) return;
    modbus_close(ctx_);
    modbus_free(ctx_);
    ctx_ = nullptr;
  }

  void write_all(int fd, const std::vector<std::uint8_t>& f) {
    std::size_t done = 0;
    for (int spins = 0; done < f.size() && spins < 1000; ++spins) {
      const ssize_t w = ::write(fd, f.data() + done, f.size() - done);
      if (w > 0) {
        done += static_cast<std::size_t>(w);
      } else if (w < 0 && errno != EAGAIN && errno != EINTR) {
        return;
      } else {
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
      }
    }
  }

  void loop() {
    std::uint8_t req[MODBUS_RTU_MAX_ADU_LENGTH];
    auto deaf_until = std::chrono::steady_clock::now();
    while (!stop_.signalled()) {
      if (!ctx_) {  // the line went away (the pty's other side closed): try again
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
        std::string why;
        open(&why);
        continue;
      }
      const int fd = modbus_get_socket(ctx_);
      bool hup = false;
      if (!stop_.wait_readable(fd, -1, &hup)) continue;
      if (hup) {
        close();
        continue;
      }
      const int rc = modbus_receive(ctx_, req);
      if (rc < 0) {
        // Garbage, a bad CRC or a frame cut short: drop what is buffered, listen on.
        if (errno == EIO || errno == EBADF) close();
        else modbus_flush(ctx_);
        continue;
      }
      if (rc < 4) continue;  // not for our slave address (or nothing)
      if (std::chrono::steady_clock::now() < deaf_until) continue;
      const std::uint8_t slave = req[0];
      // A broadcast (slave 0) is never executed: a write meant for every machine on the
      // bus must not begin, commit or stop anyone's job, and it cannot be answered.
      if (slave == 0) continue;
      const auto pdu = std::span<const std::uint8_t>(req + 1, static_cast<std::size_t>(rc - 3));
      const std::vector<std::uint8_t> reply = serve_modbus_pdu(device_, kRtuClient, pdu);
      if (faults_.take_drop()) {
        deaf_until = std::chrono::steady_clock::now() +
                     std::chrono::milliseconds(faults_.plan().drop_ms);
        continue;
      }
      std::vector<std::uint8_t> frame;
      frame.reserve(reply.size() + 3);
      frame.push_back(slave);
      frame.insert(frame.end(), reply.begin(), reply.end());
      const std::uint16_t crc = modbus_crc16(frame);
      frame.push_back(static_cast<std::uint8_t>(crc & 0xFF));
      frame.push_back(static_cast<std::uint8_t>(crc >> 8));
      if (faults_.corrupt_reply()) frame[frame.size() - 3] ^= 0x01;
      write_all(fd, frame);
    }
  }

  protocol::MachineUri uri_;
  protocol::RegisterDevice& device_;
  FaultInjector& faults_;
  modbus_t* ctx_ = nullptr;
  StopPipe stop_;
  std::thread thread_;
};

}  // namespace

std::unique_ptr<Server> start_modbus_rtu_server(const protocol::MachineUri& uri,
                                                protocol::RegisterDevice& device,
                                                FaultInjector& faults) {
  return std::make_unique<RtuServer>(uri, device, faults);
}

}  // namespace cloudrp::sim

#include "drivers/modbus_link.h"

#include <fmt/format.h>
#include <modbus/modbus.h>

#include <cerrno>
#include <chrono>
#include <thread>

#include "drivers/protocol/register_map.h"

namespace cloudrp::drivers {
namespace {

class ModbusLink final : public Link {
 public:
  ModbusLink(protocol::MachineUri uri, LinkOptions options)
      : uri_(std::move(uri)), options_(options), name_(uri_.to_string()) {
    open();
  }
  ~ModbusLink() override { close(); }

  std::vector<std::uint16_t> read_registers(std::uint16_t address, std::uint16_t count) override {
    if (count == 0 || count > max_read())
      throw LinkError(LinkErrc::io, fmt::format("{}: read of {} registers (1..{})", name_, count,
                                                max_read()));
    std::vector<std::uint16_t> out(count);
    transact(fmt::format("read of {} registers at {}", count, address), [&] {
      return modbus_read_registers(ctx_, address, count, out.data());
    });
    return out;
  }

  void write_registers(std::uint16_t address, std::span<const std::uint16_t> values) override {
    if (values.empty() || values.size() > max_write())
      throw LinkError(LinkErrc::io, fmt::format("{}: write of {} registers (1..{})", name_,
                                                values.size(), max_write()));
    transact(fmt::format("write of {} registers at {}", values.size(), address), [&] {
      return modbus_write_registers(ctx_, address, static_cast<int>(values.size()), values.data());
    });
  }

  std::uint16_t max_read() const override { return protocol::kMaxReadCount; }
  std::uint16_t max_write() const override { return protocol::kMaxWriteCount; }

  void reconnect() override {
    close();
    open();
  }

  std::string describe() const override { return name_; }

 private:
  bool tcp() const { return uri_.scheme == protocol::UriScheme::tcp; }

  void open() {
    if (tcp()) {
      ctx_ = modbus_new_tcp_pi(uri_.host.c_str(), std::to_string(uri_.port).c_str());
    } else {
      ctx_ = modbus_new_rtu(uri_.device.c_str(), uri_.baud, uri_.parity, uri_.data_bits,
                            uri_.stop_bits);
    }
    if (!ctx_)
      throw LinkError(LinkErrc::connect, fmt::format("{}: {}", name_, modbus_strerror(errno)));
    if (!tcp()) modbus_set_slave(ctx_, uri_.slave);
    const int ms = options_.response_timeout_ms;
    modbus_set_response_timeout(ctx_, static_cast<std::uint32_t>(ms / 1000),
                                static_cast<std::uint32_t>((ms % 1000) * 1000));
    // Between bytes of one frame: generous on a loaded machine, still below a timeout.
    const int byte_ms = std::max(50, ms / 2);
    modbus_set_byte_timeout(ctx_, static_cast<std::uint32_t>(byte_ms / 1000),
                            static_cast<std::uint32_t>((byte_ms % 1000) * 1000));
    if (modbus_connect(ctx_) != 0) {
      const int e = errno;
      modbus_free(ctx_);
      ctx_ = nullptr;
      throw LinkError(LinkErrc::connect, fmt::format("{}: cannot connect: {}", name_,
                                                     modbus_strerror(e)));
    }
  }

  void close() {
    if (!ctx_) return;
    modbus_close(ctx_);
    modbus_free(ctx_);
    ctx_ = nullptr;
  }

  static LinkErrc classify(int e) {
    switch (e) {
      case ETIMEDOUT: return LinkErrc::timeout;
      case EMBBADCRC:
      case EMBBADDATA:
      case EMBBADEXC:
      case EMBUNKEXC:
      case EMBMDATA:
      case EMBBADSLAVE: return LinkErrc::corrupt;
      case ECONNRESET:
      case ECONNREFUSED:
      case EPIPE:
      case ENOTCONN:
      case EBADF:
      case ESHUTDOWN: return LinkErrc::disconnected;
      default:
        if (e > MODBUS_ENOBASE && e <= EMBXGTAR) return LinkErrc::exception;
        return LinkErrc::io;
    }
  }

  template <class Op>
  void transact(const std::string& what, Op op) {
    LinkErrc last = LinkErrc::io;
    std::string last_msg;
    for (int attempt = 0; attempt <= options_.retries; ++attempt) {
      if (!ctx_) {
        try {
          open();
        } catch (const LinkError& e) {
          last = LinkErrc::disconnected;
          last_msg = e.what();
          std::this_thread::sleep_for(std::chrono::milliseconds(50 << std::min(attempt, 4)));
          continue;
        }
      }
      errno = 0;
      if (op() >= 0) return;
      const int e = errno;
      last = classify(e);
      last_msg = modbus_strerror(e);
      if (last == LinkErrc::exception) {
        const int code = e - MODBUS_ENOBASE;
        throw LinkError(LinkErrc::exception,
                        fmt::format("{}: {}: device exception {} ({})", name_, what, code,
                                    last_msg),
                        code);
      }
      // A corrupt frame may leave bytes behind; a timeout may leave a late answer. On
      // TCP the cheapest sure cure for both is a new connection; on RTU a flush.
      if (tcp() && last != LinkErrc::corrupt) {
        close();
      } else {
        modbus_flush(ctx_);
        if (tcp()) close();
      }
    }
    const char* kind = last == LinkErrc::timeout ? "no answer" : to_string(last);
    throw LinkError(last == LinkErrc::io ? LinkErrc::io : last,
                    fmt::format("{}: {}: {} after {} tries ({})", name_, what, kind,
                                options_.retries + 1, last_msg));
  }

  protocol::MachineUri uri_;
  LinkOptions options_;
  std::string name_;
  modbus_t* ctx_ = nullptr;
};

}  // namespace

std::unique_ptr<Link> open_modbus_link(const protocol::MachineUri& uri, const LinkOptions& options) {
  return std::make_unique<ModbusLink>(uri, options);
}

}  // namespace cloudrp::drivers

#include "drivers/serial_line_link.h"

#include <fmt/format.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <random>

#include "drivers/protocol/register_map.h"
#include "drivers/protocol/serial_line.h"
#include "drivers/serial_port.h"

namespace cloudrp::drivers {
namespace {

namespace sl = protocol::serial_line;
using Clock = std::chrono::steady_clock;

class SerialLineLink final : public Link {
 public:
  SerialLineLink(protocol::MachineUri uri, LinkOptions options)
      : uri_(std::move(uri)), options_(options), name_(uri_.to_string()),
        rng_(std::random_device{}()) {
    open();
  }
  ~SerialLineLink() override { close(); }

  std::vector<std::uint16_t> read_registers(std::uint16_t address, std::uint16_t count) override {
    if (count == 0 || count > max_read())
      throw LinkError(LinkErrc::io, fmt::format("{}: read of {} registers (1..{})", name_, count,
                                                max_read()));
    sl::Request r;
    r.kind = sl::Request::Kind::read;
    r.address = address;
    r.count = count;
    sl::Reply rep = transact(r, fmt::format("read of {} registers at {}", count, address));
    if (rep.values.size() != count)
      throw LinkError(LinkErrc::corrupt, fmt::format("{}: read of {} registers at {}: {} values "
                                                     "in the reply", name_, count, address,
                                                     rep.values.size()));
    return std::move(rep.values);
  }

  void write_registers(std::uint16_t address, std::span<const std::uint16_t> values) override {
    if (values.empty() || values.size() > max_write())
      throw LinkError(LinkErrc::io, fmt::format("{}: write of {} registers (1..{})", name_,
                                                values.size(), max_write()));
    sl::Request r;
    r.kind = sl::Request::Kind::write;
    r.address = address;
    r.values.assign(values.begin(), values.end());
    transact(r, fmt::format("write of {} registers at {}", values.size(), address));
  }

  std::uint16_t max_read() const override { return protocol::kMaxReadCount; }
  std::uint16_t max_write() const override { return protocol::kMaxWriteCount; }

  void reconnect() override {
    close();
    open();
  }
  std::string describe() const override { return name_; }

 private:
  void open() {
    std::string why;
    fd_ = drivers::open_serial_port(uri_.device, {uri_.baud, 'N', 8, 1}, &why);
    if (fd_ < 0)
      throw LinkError(LinkErrc::connect, fmt::format("{}: cannot open {}: {}", name_,
                                                     uri_.device, why));
    std::string msg;
    if (!sync(options_.retries, &msg)) {
      close();
      throw LinkError(LinkErrc::timeout, fmt::format("{}: no answer to sync ({})", name_, msg));
    }
  }

  void close() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
    assembler_.clear();
  }

  void send(const std::string& line) {
    std::size_t done = 0;
    const auto deadline = Clock::now() + std::chrono::milliseconds(options_.response_timeout_ms);
    while (done < line.size()) {
      const ssize_t n = ::write(fd_, line.data() + done, line.size() - done);
      if (n > 0) {
        done += static_cast<std::size_t>(n);
        continue;
      }
      if (n < 0 && errno != EAGAIN && errno != EINTR)
        throw LinkError(LinkErrc::disconnected, fmt::format("{}: write: {}", name_,
                                                            std::strerror(errno)));
      if (Clock::now() > deadline)
        throw LinkError(LinkErrc::timeout, fmt::format("{}: write blocked", name_));
      pollfd p{fd_, POLLOUT, 0};
      ::poll(&p, 1, 10);
    }
  }

  // Next line from the device before `deadline`, or nullopt on timeout.
  std::optional<std::string> receive(Clock::time_point deadline) {
    for (;;) {
      if (!pending_.empty()) {
        std::string l = std::move(pending_.front());
        pending_.erase(pending_.begin());
        return l;
      }
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
      if (left <= 0) return std::nullopt;
      pollfd p{fd_, POLLIN, 0};
      const int rc = ::poll(&p, 1, static_cast<int>(left));
      if (rc < 0 && errno == EINTR) continue;
      if (rc <= 0) return std::nullopt;
      char buf[1024];
      const ssize_t n = ::read(fd_, buf, sizeof buf);
      if (n < 0 && (errno == EAGAIN || errno == EINTR)) continue;
      if (n <= 0) {
        // A pty whose other end is closed reads EIO/0: the line is gone for now.
        ::usleep(10000);
        continue;
      }
      assembler_.feed(std::span<const char>(buf, static_cast<std::size_t>(n)),
                      [&](std::string_view line, bool overlong) {
                        if (!overlong && !line.empty()) pending_.emplace_back(line);
                      });
    }
  }

  void flush_input() {
    ::tcflush(fd_, TCIFLUSH);
    pending_.clear();
    assembler_.clear();
  }

  bool sync(int retries, std::string* why) {
    for (int attempt = 0; attempt <= retries; ++attempt) {
      // A fresh nonce per attempt: the device refuses one it synced with before (a stale
      // copy must not rewind it), and an attempt whose answer was lost may have been one.
      const std::uint32_t nonce = static_cast<std::uint32_t>(rng_()) | 1u;
      sl::Request s;
      s.kind = sl::Request::Kind::sync;
      s.nonce = nonce;
      const std::string line = sl::format_request(s);
      flush_input();
      send(line);
      const auto deadline = Clock::now() + std::chrono::milliseconds(options_.response_timeout_ms);
      while (auto got = receive(deadline)) {
        const auto rep = sl::parse_reply(*got);
        if (rep && rep->kind == sl::Reply::Kind::sync && rep->nonce == nonce) {
          seq_ = 0;
          return true;
        }
        if (rep && rep->kind == sl::Reply::Kind::resend) break;  // sync garbled: send again
      }
      if (why) *why = fmt::format("{} tries", attempt + 1);
    }
    return false;
  }

  sl::Reply transact(sl::Request r, const std::string& what) {
    if (fd_ < 0) open();
    r.seq = ++seq_;
    std::string line = sl::format_request(r);
    flush_input();  // the previous line is answered: anything waiting is stale
    LinkErrc last = LinkErrc::timeout;
    std::string last_msg = "no answer";
    for (int attempt = 0; attempt <= options_.retries; ++attempt) {
      send(line);
      const auto deadline = Clock::now() + std::chrono::milliseconds(options_.response_timeout_ms);
      bool resend = false;
      while (!resend) {
        auto got = receive(deadline);
        if (!got) {
          last = LinkErrc::timeout;
          last_msg = "no answer";
          break;
        }
        std::string why;
        const auto rep = sl::parse_reply(*got, &why);
        if (!rep) {  // garbled reply: ask again (the device replays, never re-executes)
          last = LinkErrc::corrupt;
          last_msg = "corrupt reply: " + why;
          resend = true;
          continue;
        }
        switch (rep->kind) {
          case sl::Reply::Kind::ok:
            if (rep->seq == r.seq) return *rep;
            break;  // a stale answer to an earlier copy of a line: ignore
          case sl::Reply::Kind::exception:
            if (rep->seq != r.seq) break;
            throw LinkError(LinkErrc::exception,
                            fmt::format("{}: {}: device exception {} ({})", name_, what,
                                        rep->code, rep->text),
                            rep->code);
          case sl::Reply::Kind::resend:
            if (rep->seq == r.seq || rep->seq == r.seq + 1) {
              last = LinkErrc::corrupt;
              last_msg = "device asked for a resend";
              resend = true;
            } else {
              // The device lost the numbering (restarted): sync and renumber.
              std::string msg;
              if (!sync(0, &msg)) {
                last = LinkErrc::timeout;
                last_msg = "no answer to sync";
                resend = true;
                break;
              }
              r.seq = ++seq_;
              line = sl::format_request(r);
              last = LinkErrc::disconnected;
              last_msg = fmt::format("device expected N{}: renumbered", rep->seq);
              resend = true;
            }
            break;
          case sl::Reply::Kind::sync: break;  // a late sync answer
        }
      }
    }
    throw LinkError(last, fmt::format("{}: {}: {} after {} tries", name_, what, last_msg,
                                      options_.retries + 1));
  }

  protocol::MachineUri uri_;
  LinkOptions options_;
  std::string name_;
  std::mt19937 rng_;
  int fd_ = -1;
  std::uint32_t seq_ = 0;
  sl::LineAssembler assembler_;
  std::vector<std::string> pending_;
};

}  // namespace

std::unique_ptr<Link> open_serial_line_link(const protocol::MachineUri& uri,
                                            const LinkOptions& options) {
  return std::make_unique<SerialLineLink>(uri, options);
}

}  // namespace cloudrp::drivers

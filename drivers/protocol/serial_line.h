// serial_line.h — the serial line protocol: register reads and writes as numbered,
// checksummed text lines with ok / resend flow control (docs/protocol.md, "Serial line").
//
// Host -> device, one request per line:
//   N<seq> R <address> <count> *<crc>          read holding registers (decimal numbers)
//   N<seq> W <address> <hex> <hex> ... *<crc>  write holding registers (1..4 hex digits each)
//   N0 S <nonce> *<crc>                        sync: start numbering again at N1
// Device -> host:
//   ok N<seq> [<hex> ...] *<crc>               executed; read values follow
//   !! N<seq> <code> <text> *<crc>             executed as a Modbus exception <code>
//   rs N<next> *<crc>                          resend: the device wants line <next>
//   ok N0 S <nonce> *<crc>                     sync done
// <crc> is 8 hex digits, CRC-32 (crc32.h) of every byte of the line before " *". Lines
// end with "\n" ("\r\n" accepted); at most kMaxLine bytes.
//
// Duplicates and skips are impossible by construction (SerialLineDevice): the device
// executes line N only if N == last executed + 1; a repeat of the last line, byte for
// byte, gets the cached reply without executing again; anything else gets "rs N<last+1>".
// The host (drivers/serial_line_link) sends one line at a time and never advances until
// it holds a valid reply for N. A sync resets numbering only for a nonce the device has
// not synced with before: a repeat of the current sync is answered without a reset, a
// stale copy of an older one (the device remembers the last kNonceHistory) gets
// "rs N<last+1>" and changes nothing, so it cannot rewind the device. The host picks a
// fresh random nonce for every sync attempt.
#pragma once

#include <cstdint>
#include <deque>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "drivers/protocol/register_device.h"

namespace cloudrp::protocol::serial_line {

inline constexpr std::size_t kMaxLine = 1024;  // bytes, newline excluded
inline constexpr std::size_t kNonceHistory = 4096;  // earlier sync nonces a device refuses

struct Request {
  enum class Kind { read, write, sync };
  Kind kind = Kind::read;
  std::uint32_t seq = 0;               // 0 only for sync
  std::uint16_t address = 0;
  std::uint16_t count = 0;             // read: registers wanted
  std::vector<std::uint16_t> values;   // write
  std::uint32_t nonce = 0;             // sync
};

struct Reply {
  enum class Kind { ok, exception, resend, sync };
  Kind kind = Kind::ok;
  std::uint32_t seq = 0;               // ok, exception: the line answered; resend: wanted
  std::vector<std::uint16_t> values;   // ok to a read
  std::uint8_t code = 0;               // exception: Modbus exception code
  std::string text;                    // exception: in words
  std::uint32_t nonce = 0;             // sync
};

// Text of a line with its checksum and "\n".
std::string format_request(const Request& r);
std::string format_reply(const Reply& r);

// Parse one line (without "\n"). nullopt with *why on any defect, checksum first.
std::optional<Request> parse_request(std::string_view line, std::string* why = nullptr);
std::optional<Reply> parse_reply(std::string_view line, std::string* why = nullptr);

// Cuts a byte stream into lines. Over-long lines are discarded up to their newline and
// reported as one empty-marked line so that the device can ask for a resend.
class LineAssembler {
 public:
  // Calls on_line(line, overlong) per complete line; "\r" before "\n" is dropped.
  void feed(std::span<const char> bytes,
            const std::function<void(std::string_view line, bool overlong)>& on_line);
  void clear();

 private:
  std::string buf_;
  bool discarding_ = false;
};

// The device side: executes request lines against a RegisterDevice by the rules above.
class SerialLineDevice {
 public:
  SerialLineDevice(RegisterDevice& device, std::uint64_t client) : device_(device), client_(client) {}

  // One received line (without "\n"; `overlong` from LineAssembler). Returns the reply
  // line to send, "" for nothing (empty input lines).
  std::string handle_line(std::string_view line, bool overlong = false);

  std::uint32_t last_executed() const { return last_; }
  std::uint64_t executed_count() const { return executed_; }  // lines executed

 private:
  std::string resend() const;

  RegisterDevice& device_;
  std::uint64_t client_;
  std::uint32_t last_ = 0;        // last executed N (0: none since sync)
  std::uint32_t last_crc_ = 0;    // checksum of that line, to recognise a true repeat
  std::string last_reply_;        // its reply, sent again for a repeat
  bool synced_ = false;
  std::uint32_t nonce_ = 0;       // of the last sync
  std::deque<std::uint32_t> old_nonces_;  // of the syncs before it, newest last
  std::uint64_t executed_ = 0;
};

}  // namespace cloudrp::protocol::serial_line

#include "drivers/protocol/machine_uri.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <set>

namespace cloudrp::protocol {
namespace {

bool fail(std::string* why, std::string msg) {
  if (why) *why = std::move(msg);
  return false;
}

template <class Int>
bool parse_int(std::string_view s, Int& out) {
  if (s.empty()) return false;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), out);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

constexpr std::array<int, 13> kBauds = {1200,  2400,  4800,   9600,   19200,  38400, 57600,
                                        115200, 230400, 460800, 500000, 921600, 1000000};

bool valid_host(std::string_view h) {
  if (h.empty() || h.size() > 253) return false;
  return std::all_of(h.begin(), h.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
           c == '.' || c == '-' || c == '_';
  });
}

bool parse_tcp(std::string_view rest, MachineUri& u, std::string* why) {
  if (rest.find_first_of("?#/") != std::string_view::npos)
    return fail(why, "tcp URI takes no path or query (expected tcp://HOST:PORT)");
  const auto colon = rest.rfind(':');
  if (colon == std::string_view::npos) return fail(why, "tcp URI needs a port (tcp://HOST:PORT)");
  const std::string_view host = rest.substr(0, colon);
  const std::string_view port = rest.substr(colon + 1);
  if (!valid_host(host)) return fail(why, fmt::format("bad host '{}'", host));
  unsigned p = 0;
  if (!parse_int(port, p) || p > 65535) return fail(why, fmt::format("bad port '{}'", port));
  u.host = std::string(host);
  u.port = static_cast<std::uint16_t>(p);
  return true;
}

bool parse_serial(std::string_view rest, MachineUri& u, std::string* why) {
  const auto q = rest.find('?');
  const std::string_view device = rest.substr(0, q);
  if (device.empty()) return fail(why, "missing device path");
  if (device.find_first_of(std::string_view("\0\n\r", 3)) != std::string_view::npos)
    return fail(why, "device path contains control characters");
  u.device = std::string(device);
  u.baud = u.scheme == UriScheme::rtu ? 19200 : 115200;
  if (q == std::string_view::npos) return true;

  std::set<std::string, std::less<>> seen;
  std::string_view query = rest.substr(q + 1);
  while (!query.empty()) {
    const auto amp = query.find('&');
    const std::string_view item = query.substr(0, amp);
    query = amp == std::string_view::npos ? std::string_view{} : query.substr(amp + 1);
    const auto eq = item.find('=');
    if (eq == std::string_view::npos)
      return fail(why, fmt::format("query item '{}' is not KEY=VALUE", item));
    const std::string_view key = item.substr(0, eq);
    const std::string_view val = item.substr(eq + 1);
    if (!seen.insert(std::string(key)).second)
      return fail(why, fmt::format("query key '{}' given twice", key));
    const bool rtu = u.scheme == UriScheme::rtu;
    if (key == "baud") {
      if (!parse_int(val, u.baud) ||
          std::find(kBauds.begin(), kBauds.end(), u.baud) == kBauds.end())
        return fail(why, fmt::format("bad baud '{}' (a standard rate 1200..1000000)", val));
    } else if (rtu && key == "parity") {
      if (val.size() != 1 || std::string_view("NEOneo").find(val[0]) == std::string_view::npos)
        return fail(why, fmt::format("bad parity '{}' (N, E or O)", val));
      u.parity = static_cast<char>(val[0] >= 'a' ? val[0] - 'a' + 'A' : val[0]);
    } else if (rtu && key == "slave") {
      if (!parse_int(val, u.slave) || u.slave < 1 || u.slave > 247)
        return fail(why, fmt::format("bad slave '{}' (1..247)", val));
    } else if (rtu && key == "data") {
      if (!parse_int(val, u.data_bits) || (u.data_bits != 7 && u.data_bits != 8))
        return fail(why, fmt::format("bad data bits '{}' (7 or 8)", val));
    } else if (rtu && key == "stop") {
      if (!parse_int(val, u.stop_bits) || (u.stop_bits != 1 && u.stop_bits != 2))
        return fail(why, fmt::format("bad stop bits '{}' (1 or 2)", val));
    } else {
      return fail(why, fmt::format("unknown query key '{}' (known: {})", key,
                                   rtu ? "baud, parity, slave, data, stop" : "baud"));
    }
  }
  return true;
}

}  // namespace

const char* scheme_name(UriScheme s) {
  switch (s) {
    case UriScheme::tcp: return "tcp";
    case UriScheme::rtu: return "rtu";
    case UriScheme::serial: return "serial";
  }
  return "?";
}

std::string MachineUri::to_string() const {
  switch (scheme) {
    case UriScheme::tcp: return fmt::format("tcp://{}:{}", host, port);
    case UriScheme::rtu:
      return fmt::format("rtu://{}?baud={}&parity={}&slave={}", device, baud, parity, slave);
    case UriScheme::serial: return fmt::format("serial://{}?baud={}", device, baud);
  }
  return {};
}

std::optional<MachineUri> parse_machine_uri(std::string_view text, std::string* why) {
  const auto sep = text.find("://");
  if (sep == std::string_view::npos) {
    fail(why, "expected SCHEME://... (tcp, rtu or serial)");
    return std::nullopt;
  }
  const std::string_view scheme = text.substr(0, sep);
  const std::string_view rest = text.substr(sep + 3);
  MachineUri u;
  bool ok = false;
  if (scheme == "tcp") {
    u.scheme = UriScheme::tcp;
    ok = parse_tcp(rest, u, why);
  } else if (scheme == "rtu" || scheme == "serial") {
    u.scheme = scheme == "rtu" ? UriScheme::rtu : UriScheme::serial;
    ok = parse_serial(rest, u, why);
  } else {
    fail(why, fmt::format("unknown scheme '{}' (tcp, rtu or serial)", scheme));
  }
  if (!ok) return std::nullopt;
  return u;
}

}  // namespace cloudrp::protocol

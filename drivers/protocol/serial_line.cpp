#include "drivers/protocol/serial_line.h"

#include <algorithm>

#include <fmt/format.h>

#include <charconv>

#include "drivers/protocol/crc32.h"
#include "drivers/protocol/register_map.h"

namespace cloudrp::protocol::serial_line {
namespace {

std::string seal(std::string body) {
  const std::uint32_t c = crc32(body);
  body += fmt::format(" *{:08x}\n", c);
  return body;
}

bool fail(std::string* why, const char* what) {
  if (why) *why = what;
  return false;
}

// A tokenizer over single-space-separated fields.
struct Fields {
  std::string_view rest;
  bool next(std::string_view& out) {
    if (rest.empty()) return false;
    const auto sp = rest.find(' ');
    out = rest.substr(0, sp);
    rest = sp == std::string_view::npos ? std::string_view{} : rest.substr(sp + 1);
    return !out.empty();
  }
};

// Numbers are written one way only (decimal, or lower-case hex), so that no corruption
// of a digit's case can pass for the same value.
template <class Int>
bool number(std::string_view s, Int& out, int base = 10) {
  if (s.empty() || s.size() > 10) return false;
  for (char c : s)
    if (!((c >= '0' && c <= '9') || (base == 16 && c >= 'a' && c <= 'f'))) return false;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), out, base);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

// Splits off the checksum and verifies it; `body` is the text before " *".
bool unseal(std::string_view line, std::string_view& body, std::string* why) {
  if (line.size() > kMaxLine) return fail(why, "line too long");
  if (line.size() < 11) return fail(why, "line too short");
  const std::string_view tail = line.substr(line.size() - 10);
  if (tail[0] != ' ' || tail[1] != '*') return fail(why, "no checksum");
  std::uint32_t c = 0;
  if (!number(tail.substr(2), c, 16)) return fail(why, "bad checksum digits");
  body = line.substr(0, line.size() - 10);
  if (crc32(body) != c) return fail(why, "checksum mismatch");
  return true;
}

bool seq_field(std::string_view f, std::uint32_t& seq) {
  return f.size() >= 2 && f[0] == 'N' && number(f.substr(1), seq);
}

bool hex_word(std::string_view f, std::uint16_t& w) { return f.size() <= 4 && number(f, w, 16); }

std::string hex_words(std::string s, std::span<const std::uint16_t> w) {
  for (std::uint16_t v : w) s += fmt::format(" {:04x}", v);
  return s;
}

}  // namespace

std::string format_request(const Request& r) {
  switch (r.kind) {
    case Request::Kind::read: return seal(fmt::format("N{} R {} {}", r.seq, r.address, r.count));
    case Request::Kind::write:
      return seal(hex_words(fmt::format("N{} W {}", r.seq, r.address), r.values));
    case Request::Kind::sync: return seal(fmt::format("N0 S {:08x}", r.nonce));
  }
  return {};
}

std::string format_reply(const Reply& r) {
  switch (r.kind) {
    case Reply::Kind::ok: return seal(hex_words(fmt::format("ok N{}", r.seq), r.values));
    case Reply::Kind::exception: return seal(fmt::format("!! N{} {} {}", r.seq, r.code, r.text));
    case Reply::Kind::resend: return seal(fmt::format("rs N{}", r.seq));
    case Reply::Kind::sync: return seal(fmt::format("ok N0 S {:08x}", r.nonce));
  }
  return {};
}

std::optional<Request> parse_request(std::string_view line, std::string* why) {
  std::string_view body;
  if (!unseal(line, body, why)) return std::nullopt;
  Fields f{body};
  std::string_view tok;
  Request r;
  if (!f.next(tok) || !seq_field(tok, r.seq)) return fail(why, "no line number"), std::nullopt;
  if (!f.next(tok) || tok.size() != 1) return fail(why, "no command"), std::nullopt;
  const char cmd = tok[0];
  if (cmd == 'S') {
    r.kind = Request::Kind::sync;
    if (r.seq != 0) return fail(why, "sync must be N0"), std::nullopt;
    if (!f.next(tok) || tok.size() != 8 || !number(tok, r.nonce, 16))
      return fail(why, "bad sync nonce"), std::nullopt;
  } else if (r.seq == 0) {
    return fail(why, "N0 is reserved for sync"), std::nullopt;
  } else if (cmd == 'R') {
    r.kind = Request::Kind::read;
    if (!f.next(tok) || !number(tok, r.address)) return fail(why, "bad address"), std::nullopt;
    if (!f.next(tok) || !number(tok, r.count)) return fail(why, "bad count"), std::nullopt;
  } else if (cmd == 'W') {
    r.kind = Request::Kind::write;
    if (!f.next(tok) || !number(tok, r.address)) return fail(why, "bad address"), std::nullopt;
    while (f.next(tok)) {
      std::uint16_t w = 0;
      if (!hex_word(tok, w)) return fail(why, "bad value"), std::nullopt;
      r.values.push_back(w);
    }
    if (r.values.empty()) return fail(why, "write without values"), std::nullopt;
  } else {
    return fail(why, "unknown command"), std::nullopt;
  }
  if (!f.rest.empty() || f.next(tok)) return fail(why, "trailing fields"), std::nullopt;
  return r;
}

std::optional<Reply> parse_reply(std::string_view line, std::string* why) {
  std::string_view body;
  if (!unseal(line, body, why)) return std::nullopt;
  Fields f{body};
  std::string_view kind, tok;
  Reply r;
  if (!f.next(kind)) return fail(why, "empty reply"), std::nullopt;
  if (!f.next(tok) || !seq_field(tok, r.seq)) {
    if (!(tok == "N0" && kind == "ok")) return fail(why, "no line number"), std::nullopt;
  }
  if (kind == "ok") {
    if (r.seq == 0) {
      r.kind = Reply::Kind::sync;
      if (!f.next(tok) || tok != "S" || !f.next(tok) || tok.size() != 8 ||
          !number(tok, r.nonce, 16))
        return fail(why, "bad sync reply"), std::nullopt;
    } else {
      r.kind = Reply::Kind::ok;
      while (f.next(tok)) {
        std::uint16_t w = 0;
        if (!hex_word(tok, w)) return fail(why, "bad value"), std::nullopt;
        r.values.push_back(w);
      }
    }
  } else if (kind == "!!") {
    r.kind = Reply::Kind::exception;
    if (!f.next(tok) || !number(tok, r.code) || r.code == 0)
      return fail(why, "bad exception code"), std::nullopt;
    r.text = std::string(f.rest);
    f.rest = {};
  } else if (kind == "rs") {
    r.kind = Reply::Kind::resend;
  } else {
    return fail(why, "unknown reply"), std::nullopt;
  }
  if (!f.rest.empty()) return fail(why, "trailing fields"), std::nullopt;
  return r;
}

void LineAssembler::feed(std::span<const char> bytes,
                         const std::function<void(std::string_view, bool)>& on_line) {
  for (char c : bytes) {
    if (c == '\n') {
      if (!buf_.empty() && buf_.back() == '\r') buf_.pop_back();
      on_line(buf_, discarding_);
      buf_.clear();
      discarding_ = false;
    } else if (!discarding_) {
      if (buf_.size() >= kMaxLine + 1) {  // +1: room for a "\r"
        discarding_ = true;
        buf_.clear();
      } else {
        buf_.push_back(c);
      }
    }
  }
}

void LineAssembler::clear() {
  buf_.clear();
  discarding_ = false;
}

std::string SerialLineDevice::resend() const {
  return format_reply({Reply::Kind::resend, last_ + 1, {}, 0, {}, 0});
}

std::string SerialLineDevice::handle_line(std::string_view line, bool overlong) {
  if (overlong) return resend();
  if (line.empty()) return {};
  const auto req = parse_request(line);
  if (!req) return resend();
  if (req->kind == Request::Kind::sync) {
    if (!synced_ || req->nonce != nonce_) {
      // A nonce this device synced with before is a stale copy of an old sync: executing
      // it would rewind the numbering and let old lines run again. Refused like any line
      // out of place; the host picks a fresh nonce and syncs again.
      if (std::find(old_nonces_.begin(), old_nonces_.end(), req->nonce) != old_nonces_.end())
        return resend();
      if (synced_) {
        old_nonces_.push_back(nonce_);
        if (old_nonces_.size() > kNonceHistory) old_nonces_.pop_front();
      }
      synced_ = true;
      nonce_ = req->nonce;
      last_ = 0;
      last_reply_.clear();
    }
    Reply r;
    r.kind = Reply::Kind::sync;
    r.nonce = nonce_;
    return format_reply(r);
  }
  const std::uint32_t line_crc = crc32(line);
  if (req->seq == last_ && last_ != 0) {
    if (line_crc == last_crc_) return last_reply_;  // a true repeat: replay, do not execute
    return format_reply({Reply::Kind::exception, req->seq, {}, 3,
                         "line number reused for a different line", 0});
  }
  if (req->seq != last_ + 1) return resend();

  Reply rep;
  rep.seq = req->seq;
  DeviceException ex = DeviceException::none;
  if (req->kind == Request::Kind::read) {
    if (req->count == 0 || req->count > kMaxReadCount) {
      ex = DeviceException::illegal_data_value;
    } else {
      ReadReply rr = device_.read(client_, req->address, req->count);
      ex = rr.exception;
      rep.values = std::move(rr.values);
    }
  } else {
    if (req->values.size() > kMaxWriteCount)
      ex = DeviceException::illegal_data_value;
    else
      ex = device_.write(client_, req->address, req->values);
  }
  if (ex != DeviceException::none) {
    rep.kind = Reply::Kind::exception;
    rep.code = static_cast<std::uint8_t>(ex);
    rep.values.clear();
    switch (ex) {
      case DeviceException::illegal_function: rep.text = "illegal function"; break;
      case DeviceException::illegal_data_address: rep.text = "illegal data address"; break;
      case DeviceException::illegal_data_value: rep.text = "illegal data value"; break;
      case DeviceException::device_failure: rep.text = "device failure"; break;
      case DeviceException::busy: rep.text = "busy"; break;
      default: rep.text = "exception"; break;
    }
  }
  last_ = req->seq;
  last_crc_ = line_crc;
  last_reply_ = format_reply(rep);
  ++executed_;
  return last_reply_;
}

}  // namespace cloudrp::protocol::serial_line

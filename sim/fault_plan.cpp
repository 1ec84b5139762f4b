#include "sim/fault_plan.h"

#include <fmt/format.h>

#include <charconv>
#include <chrono>
#include <stdexcept>
#include <thread>

namespace cloudrp::sim {
namespace {

template <class Int>
Int number(const std::string& spec, std::string_view s, Int lo, Int hi) {
  Int v{};
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || r.ec != std::errc() || r.ptr != s.data() + s.size() || v < lo || v > hi)
    throw std::invalid_argument(fmt::format("--fault '{}': '{}' is not a number in {}..{}", spec,
                                            s, lo, hi));
  return v;
}

}  // namespace

bool FaultPlan::any() const {
  return drop_after || busy_every || error_at >= 0 || corrupt_every || stall_ms ||
         power_loss_at >= 0 || power_loss_during >= 0 || power_cut_at > 0 || power_cut_count;
}

std::string FaultPlan::describe() const {
  std::string s;
  auto add = [&](const std::string& x) { s += (s.empty() ? "" : " ") + x; };
  if (drop_after) add(fmt::format("drop-after={}:{}", drop_after, drop_ms));
  if (busy_every) add(fmt::format("busy-every={}", busy_every));
  if (error_at >= 0) add(fmt::format("error-at={}:{}", error_at, error_code));
  if (corrupt_every) add(fmt::format("corrupt-every={}", corrupt_every));
  if (stall_ms) add(stall_at ? fmt::format("stall-ms={}@{}", stall_ms, stall_at)
                             : fmt::format("stall-ms={}", stall_ms));
  if (power_loss_at >= 0) add(fmt::format("power-loss-at={}", power_loss_at));
  if (power_loss_during >= 0) add(fmt::format("power-loss-during={}", power_loss_during));
  if (power_cut_at > 0) add(fmt::format("power-cut={}", power_cut_at));
  if (power_cut_count) add("power-cut=count");
  return s;
}

FaultPlan parse_fault_plan(const std::vector<std::string>& specs) {
  FaultPlan p;
  constexpr std::uint32_t kBig = 1u << 30;
  for (const std::string& spec : specs) {
    const auto eq = spec.find('=');
    if (eq == std::string::npos)
      throw std::invalid_argument(fmt::format("--fault '{}': expected NAME=VALUE", spec));
    const std::string name = spec.substr(0, eq);
    const std::string_view value = std::string_view(spec).substr(eq + 1);
    auto split = [&](char sep) {
      const auto at = value.find(sep);
      if (at != std::string_view::npos && at + 1 == value.size())
        throw std::invalid_argument(fmt::format("--fault '{}': nothing after '{}'", spec, sep));
      return std::pair{value.substr(0, at),
                       at == std::string_view::npos ? std::string_view{} : value.substr(at + 1)};
    };
    if (name == "drop-after") {
      const auto [n, ms] = split(':');
      p.drop_after = number<std::uint32_t>(spec, n, 1, kBig);
      if (!ms.empty()) p.drop_ms = number<int>(spec, ms, 1, 600000);
    } else if (name == "busy-every") {
      p.busy_every = number<std::uint32_t>(spec, value, 1, kBig);
    } else if (name == "error-at") {
      const auto [n, code] = split(':');
      p.error_at = number<std::int64_t>(spec, n, 0, kBig);
      if (!code.empty()) p.error_code = number<std::uint16_t>(spec, code, 1, 65535);
    } else if (name == "corrupt-every") {
      p.corrupt_every = number<std::uint32_t>(spec, value, 1, kBig);
    } else if (name == "stall-ms") {
      const auto [ms, at] = split('@');
      p.stall_ms = number<int>(spec, ms, 1, 600000);
      if (!at.empty()) p.stall_at = number<std::uint32_t>(spec, at, 1, kBig);
    } else if (name == "power-loss-at") {
      p.power_loss_at = number<std::int64_t>(spec, value, 1, kBig);
    } else if (name == "power-loss-during") {
      p.power_loss_during = number<std::int64_t>(spec, value, 0, kBig);
    } else if (name == "power-cut") {
      if (value == "count") {
        p.power_cut_count = true;
        p.power_cut_at = 0;
      } else {
        p.power_cut_at = number<std::uint64_t>(spec, value, 1, kBig);
        p.power_cut_count = false;
      }
    } else {
      throw std::invalid_argument(fmt::format(
          "--fault '{}': unknown fault '{}' (drop-after, busy-every, error-at, corrupt-every, "
          "stall-ms, power-loss-at, power-loss-during, power-cut)", spec, name));
    }
  }
  return p;
}

bool FaultInjector::on_request() {
  const std::uint64_t n = ++requests_;
  if (plan_.stall_ms > 0 && (plan_.stall_at == 0 || n == plan_.stall_at)) {
    ++stall_;
    std::this_thread::sleep_for(std::chrono::milliseconds(plan_.stall_ms));
  }
  const bool busy = plan_.busy_every > 0 && n % plan_.busy_every == 0;
  busy_ += busy;
  return busy;
}

bool FaultInjector::corrupt_reply() {
  const std::uint64_t n = ++replies_;
  const bool corrupt = plan_.corrupt_every > 0 && n % plan_.corrupt_every == 0;
  corrupt_ += corrupt;
  return corrupt;
}

std::string FaultInjector::tally() const {
  return fmt::format("busy={} corrupt={} stall={} drop={}", busy_.load(), corrupt_.load(),
                     stall_.load(), dropped_.load() ? 1 : 0);
}

void FaultInjector::on_commit() {
  const std::uint64_t n = ++commits_;
  if (plan_.drop_after > 0 && n == plan_.drop_after) drop_due_ = true;
}

bool FaultInjector::take_drop() {
  if (!drop_due_.load()) return false;
  bool expected = false;
  return dropped_.compare_exchange_strong(expected, true);
}

}  // namespace cloudrp::sim

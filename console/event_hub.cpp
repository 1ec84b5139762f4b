#include "console/event_hub.h"

namespace cloudrp::console {

std::uint64_t EventHub::publish(nlohmann::json event) {
  std::uint64_t n = 0;
  {
    std::lock_guard lock(mu_);
    n = next_++;
    event["seq"] = n;
    kept_.emplace_back(n, event.dump());
    while (kept_.size() > kKeep) kept_.pop_front();
  }
  cv_.notify_all();
  return n;
}

EventHub::Batch EventHub::wait_after(std::uint64_t after, std::chrono::milliseconds timeout) {
  std::unique_lock lock(mu_);
  cv_.wait_for(lock, timeout, [&] { return closed_ || next_ - 1 > after; });
  Batch b;
  b.closed = closed_;
  if (!kept_.empty() && kept_.front().first > after + 1) b.gap = true;
  for (const auto& e : kept_)
    if (e.first > after) b.events.push_back(e);
  return b;
}

std::uint64_t EventHub::last() const {
  std::lock_guard lock(mu_);
  return next_ - 1;
}

void EventHub::close() {
  {
    std::lock_guard lock(mu_);
    closed_ = true;
  }
  cv_.notify_all();
}

}  // namespace cloudrp::console

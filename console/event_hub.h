// event_hub.h — the live feed behind GET /api/events (Server-Sent Events).
//
// publish() numbers each event (a JSON object: a job's state change, a built layer, a
// machine's state) and keeps the last kKeep; a reader asks for the events after the
// last number it saw, waiting up to a timeout for one to come. close() wakes every
// reader for good (server shutdown). A reader that fell more than kKeep behind gets
// the oldest kept events and a "gap" flag, so it refetches the whole state. Thread-safe.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <mutex>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace cloudrp::console {

class EventHub {
 public:
  static constexpr std::size_t kKeep = 2000;

  struct Batch {
    std::vector<std::pair<std::uint64_t, std::string>> events;  // (number, JSON text)
    bool gap = false;      // events after `after` were dropped before this reader saw them
    bool closed = false;   // the hub is closed: the reader should stop
  };

  // Returns the event's number (1, 2, ...).
  std::uint64_t publish(nlohmann::json event);
  Batch wait_after(std::uint64_t after, std::chrono::milliseconds timeout);
  std::uint64_t last() const;
  void close();

 private:
  mutable std::mutex mu_;
  std::condition_variable cv_;
  std::deque<std::pair<std::uint64_t, std::string>> kept_;
  std::uint64_t next_ = 1;
  bool closed_ = false;
};

}  // namespace cloudrp::console

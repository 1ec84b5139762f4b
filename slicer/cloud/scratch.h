// scratch.h — a short-lived buffer of n values: on the stack when n <= N, else on the
// heap. For the neighbour lists of queries that run millions of times, each a few
// microseconds (a plane fit, a scanned-surface sample, a k-d tree query), where two
// heap allocations per call would be a measurable share of the call.
#pragma once

#include <cstddef>
#include <vector>

namespace cloudrp {

template <class T, std::size_t N>
class Scratch {
 public:
  explicit Scratch(std::size_t n) {
    if (n > N) {
      heap_.resize(n);
      data_ = heap_.data();
    }
  }
  Scratch(const Scratch&) = delete;
  Scratch& operator=(const Scratch&) = delete;
  T* data() { return data_; }

 private:
  T local_[N];
  std::vector<T> heap_;
  T* data_ = local_;
};

}  // namespace cloudrp

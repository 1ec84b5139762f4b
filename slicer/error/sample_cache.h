// sample_cache.h — the scanned surface's answers at fixed places, kept for a judge that
// asks at the same places again.
//
// The thickness search judges several candidate thicknesses of one layer; all of them
// have the same bottom plane, and the cap cells on it lie on one grid (part_surface_error:
// cap cells are anchored to multiples of their side, not to a cap's own bounding box), so
// the candidates ask the scanned surface about the same points again and again. A
// ScanSample is a pure function of the query point (scan_surface.h), so an answer kept
// is the answer recomputed: the figures do not change, only the time.
//
// Keys: the cap plane's height (its exact bits) and the cell's grid level and indices.
// Thread-safe for concurrent find and insert (clear() is not: call it between judgements).
#pragma once

#include <tbb/concurrent_unordered_map.h>

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <optional>

#include "slicer/error/scan_surface.h"

namespace cloudrp {

class SampleCache {
 public:
  struct Key {
    std::uint64_t z_bits;
    std::int64_t ix, iy;
    int level;
    bool operator==(const Key& o) const {
      return z_bits == o.z_bits && ix == o.ix && iy == o.iy && level == o.level;
    }
  };
  static Key key(double z, int level, std::int64_t ix, std::int64_t iy) {
    std::uint64_t bits = 0;
    std::memcpy(&bits, &z, sizeof bits);
    return Key{bits, ix, iy, level};
  }

  std::optional<ScanSample> find(const Key& k) const {
    auto it = map_.find(k);
    if (it == map_.end()) return std::nullopt;
    return it->second;
  }
  void insert(const Key& k, const ScanSample& s) { map_.emplace(k, s); }
  std::size_t size() const { return map_.size(); }
  void clear() { map_.clear(); }

 private:
  struct Hash {
    std::size_t operator()(const Key& k) const {
      std::uint64_t h = k.z_bits * 0x9e3779b97f4a7c15ULL;
      h ^= static_cast<std::uint64_t>(k.ix) + 0x7f4a7c159e3779b9ULL + (h << 6) + (h >> 2);
      h ^= static_cast<std::uint64_t>(k.iy) * 0xbf58476d1ce4e5b9ULL + (h << 6) + (h >> 2);
      h ^= static_cast<std::uint64_t>(k.level) + (h << 6) + (h >> 2);
      return static_cast<std::size_t>(h);
    }
  };
  tbb::concurrent_unordered_map<Key, ScanSample, Hash> map_;
};

}  // namespace cloudrp

#pragma once
// PoseTable: a hash map from 64-bit keys (grid::poseKey of a lattice pose or
// cell) to 64-bit values, for the per-query bookkeeping of a rollout (visited
// cells, loop stamps, lookahead results) on the hot path.
//
// Open addressing with linear probing in one flat array; clear() is O(1) (a
// generation counter marks every slot stale); the array doubles only when
// more than half full. So its size follows the number of entries of the
// largest query so far, never the map's size, and once it has held a query's
// entries, later queries of that size allocate nothing.
//
// Not thread safe. Pointers returned by find()/tryEmplace() stay valid until
// the next tryEmplace() or clear().
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace qplan::grid {

class PoseTable {
 public:
  /// The value of `key`, or null when absent.
  std::int64_t* find(std::uint64_t key) {
    if (slots_.empty()) return nullptr;
    for (std::size_t i = home(key);; i = (i + 1) & mask_) {
      Slot& s = slots_[i];
      if (s.generation != generation_) return nullptr;
      if (s.key == key) return &s.value;
    }
  }
  const std::int64_t* find(std::uint64_t key) const {
    return const_cast<PoseTable*>(this)->find(key);
  }

  /// Inserts `key` with `value` unless present. Returns the entry's value and
  /// whether it was inserted.
  std::pair<std::int64_t*, bool> tryEmplace(std::uint64_t key, std::int64_t value) {
    if (2 * (size_ + 1) > slots_.size()) grow();
    for (std::size_t i = home(key);; i = (i + 1) & mask_) {
      Slot& s = slots_[i];
      if (s.generation != generation_) {
        s = {key, value, generation_};
        ++size_;
        return {&s.value, true};
      }
      if (s.key == key) return {&s.value, false};
    }
  }

  /// Forgets every entry, keeping the storage.
  void clear() {
    size_ = 0;
    if (++generation_ == 0) {  // wrapped: stale stamps could look current
      for (Slot& s : slots_) s.generation = 0;
      generation_ = 1;
    }
  }

  std::size_t size() const { return size_; }
  /// Slots allocated (a power of two, or 0).
  std::size_t capacity() const { return slots_.size(); }

 private:
  struct Slot {
    std::uint64_t key = 0;
    std::int64_t value = 0;
    std::uint32_t generation = 0;  // current when == generation_
  };

  std::size_t home(std::uint64_t key) const {
    // splitmix64's finaliser: poseKey packs x, y and heading into few bits.
    key ^= key >> 30;
    key *= 0xbf58476d1ce4e5b9ULL;
    key ^= key >> 27;
    key *= 0x94d049bb133111ebULL;
    key ^= key >> 31;
    return static_cast<std::size_t>(key) & mask_;
  }

  void grow() {
    std::vector<Slot> old = std::move(slots_);
    const std::uint32_t old_generation = generation_;
    slots_.assign(old.empty() ? 64 : 2 * old.size(), Slot{});
    mask_ = slots_.size() - 1;
    generation_ = 1;
    size_ = 0;
    for (const Slot& s : old)
      if (s.generation == old_generation) tryEmplace(s.key, s.value);
  }

  std::vector<Slot> slots_;
  std::size_t mask_ = 0;
  std::size_t size_ = 0;
  std::uint32_t generation_ = 1;
};

}  // namespace qplan::grid

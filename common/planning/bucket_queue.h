// The open list of the time-expanded A* planners: a calendar queue of binary heaps that pops
// in one exact, deterministic order.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace ipas::planning {

// Exact order of the open list: least f first; equal f pops the larger state index (the later
// layer) first, so ties are broken the same way on every run. std heaps are max-heaps on this.
template <class Item>
struct PopsAfter {
  bool operator()(const Item& a, const Item& b) const {
    return a.f > b.f || (a.f == b.f && a.Tie() < b.Tie());
  }
};

// Open list of A*: a circular array of buckets of f-width `width` (a calendar queue) whose
// current bucket is a binary heap, with a binary heap for keys beyond the circle. It pops in
// exactly the PopsAfter order provided keys are never pushed below the last popped key's bucket,
// which holds for A* with a consistent heuristic (f never decreases along an edge; a child that
// rounds one ulp lower still lands in the current bucket). Most pushes are a push_back, so it is
// several times cheaper than one binary heap over the whole open list.
template <class Item>
class BucketQueue {
 public:
  static constexpr int kSlots = 8192;

  void Reset(double f0, double width) {
    width_ = width > 0.0 && std::isfinite(width) ? width : 1.0;
    inv_width_ = 1.0 / width_;
    for (auto& b : slots_) b.clear();
    far_.clear();
    cur_ = Index(f0);
    near_size_ = 0;
  }

  void Push(const Item& item) {
    std::int64_t k = Index(item.f);
    if (k < cur_) k = cur_;
    if (k >= cur_ + kSlots) {
      far_.push_back(item);
      std::push_heap(far_.begin(), far_.end(), PopsAfter<Item>());
      return;
    }
    std::vector<Item>& slot = slots_[k & (kSlots - 1)];
    slot.push_back(item);
    if (k == cur_) std::push_heap(slot.begin(), slot.end(), PopsAfter<Item>());
    ++near_size_;
  }

  bool Pop(Item* item) {
    std::vector<Item>* slot = &slots_[cur_ & (kSlots - 1)];
    while (slot->empty()) {
      if (near_size_ == 0) {
        if (far_.empty()) return false;
        cur_ = Index(far_.front().f) - 1;  // jump over the empty stretch
      }
      ++cur_;
      // Keys that now fall inside the circle move in before the bucket is used.
      while (!far_.empty() && Index(far_.front().f) < cur_ + kSlots) {
        std::pop_heap(far_.begin(), far_.end(), PopsAfter<Item>());
        const Item it = far_.back();
        far_.pop_back();
        const std::int64_t k = std::max(Index(it.f), cur_);
        slots_[k & (kSlots - 1)].push_back(it);
        ++near_size_;
      }
      slot = &slots_[cur_ & (kSlots - 1)];
      std::make_heap(slot->begin(), slot->end(), PopsAfter<Item>());
    }
    std::pop_heap(slot->begin(), slot->end(), PopsAfter<Item>());
    *item = slot->back();
    slot->pop_back();
    --near_size_;
    return true;
  }

  std::size_t Capacity() const {
    std::size_t c = far_.capacity();
    for (const auto& b : slots_) c += b.capacity();
    return c;
  }

 private:
  std::int64_t Index(double f) const { return static_cast<std::int64_t>(f * inv_width_); }

  std::array<std::vector<Item>, kSlots> slots_;
  std::vector<Item> far_;
  double width_ = 1.0, inv_width_ = 1.0;
  std::int64_t cur_ = 0;
  std::size_t near_size_ = 0;
};

}  // namespace ipas::planning

// A thread-safe FIFO of bounded capacity: DDS listeners push into it, the node's thread pops with
// a bounded wait. Standard library only; nothing here knows about DDS.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <mutex>
#include <optional>
#include <utility>

namespace ipas::transport {

template <class T>
class BoundedQueue {
 public:
  // capacity >= 1 items; a smaller value is taken as 1.
  explicit BoundedQueue(std::size_t capacity) : capacity_(capacity < 1 ? 1 : capacity) {}

  BoundedQueue(const BoundedQueue&) = delete;
  BoundedQueue& operator=(const BoundedQueue&) = delete;

  // Appends `item` unless the queue is full; a full queue keeps what it has (the order of what
  // was delivered stays intact) and counts the refused item in dropped(). Never blocks.
  bool TryPush(T&& item) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (items_.size() >= capacity_) {
        ++dropped_;
        return false;
      }
      items_.push_back(std::move(item));
    }
    ready_.notify_one();
    return true;
  }

  // The oldest item, waiting at most `timeout` for one; nullopt when none came in time. A zero
  // (or negative) timeout never enters the condition variable: a wait with a deadline already
  // past is still a futex call that can switch the thread out, several times a lockstep tick.
  template <class Rep, class Period>
  std::optional<T> Pop(std::chrono::duration<Rep, Period> timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    if (items_.empty()) {
      if (timeout <= timeout.zero()) return std::nullopt;
      if (!ready_.wait_for(lock, timeout, [this] { return !items_.empty(); })) return std::nullopt;
    }
    T item = std::move(items_.front());
    items_.pop_front();
    return item;
  }

  std::size_t size() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return items_.size();
  }
  std::size_t capacity() const { return capacity_; }
  std::uint64_t dropped() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return dropped_;
  }

 private:
  const std::size_t capacity_;
  mutable std::mutex mutex_;
  std::condition_variable ready_;
  std::deque<T> items_;
  std::uint64_t dropped_ = 0;
};

}  // namespace ipas::transport

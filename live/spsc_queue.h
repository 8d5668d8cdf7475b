#pragma once

#include <atomic>
#include <cstddef>
#include <memory>
#include <new>
#include <stdexcept>
#include <string>

namespace forcesync::live {

/// A bounded lock-free queue of one producer thread and one consumer thread (a ring of
/// `capacity` slots allocated once, when it is made). TryPush never blocks and never allocates: on
/// a full ring it returns false and the caller counts the drop. TryPop likewise on an empty ring.
/// The two indices live on cache lines of their own so that the producer (the run's tick) and the
/// consumer (the server's thread) do not share a line they both write.
///
/// T must be default-constructible and copy-assignable; slots are written in place (Emplace) so a
/// large T is filled without a temporary.
template <typename T>
class SpscQueue {
 public:
  /// capacity ≥ 1 slots.
  explicit SpscQueue(size_t capacity) : capacity_(capacity) {
    if (capacity == 0) throw std::invalid_argument("SpscQueue: capacity 0; it must be at least 1");
    slots_ = std::make_unique<T[]>(capacity);
  }

  size_t capacity() const { return capacity_; }

  /// Producer: fills the next free slot with `fill(T&)` and publishes it; false (nothing called)
  /// if the queue is full.
  template <typename Fill>
  bool Emplace(Fill&& fill) {
    const size_t head = head_.load(std::memory_order_relaxed);
    if (head - tail_cache_ >= capacity_) {
      tail_cache_ = tail_.load(std::memory_order_acquire);
      if (head - tail_cache_ >= capacity_) return false;
    }
    fill(slots_[head % capacity_]);
    head_.store(head + 1, std::memory_order_release);
    return true;
  }
  bool TryPush(const T& value) {
    return Emplace([&](T& slot) { slot = value; });
  }

  /// Consumer: hands the oldest slot to `use(const T&)` and frees it; false if empty.
  template <typename Use>
  bool Consume(Use&& use) {
    const size_t tail = tail_.load(std::memory_order_relaxed);
    if (tail == head_cache_) {
      head_cache_ = head_.load(std::memory_order_acquire);
      if (tail == head_cache_) return false;
    }
    use(static_cast<const T&>(slots_[tail % capacity_]));
    tail_.store(tail + 1, std::memory_order_release);
    return true;
  }
  bool TryPop(T* out) {
    return Consume([&](const T& slot) { *out = slot; });
  }

  /// Messages in the queue (exact only when neither side is running).
  size_t size_approx() const {
    return head_.load(std::memory_order_acquire) - tail_.load(std::memory_order_acquire);
  }

 private:
  static constexpr size_t kLine = 64;
  const size_t capacity_;
  std::unique_ptr<T[]> slots_;
  alignas(kLine) std::atomic<size_t> head_{0};  ///< written by the producer
  size_t tail_cache_ = 0;                       ///< the producer's last look at tail_
  alignas(kLine) std::atomic<size_t> tail_{0};  ///< written by the consumer
  size_t head_cache_ = 0;                       ///< the consumer's last look at head_
};

}  // namespace forcesync::live

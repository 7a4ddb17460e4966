#pragma once
// A lock-free single-producer / single-consumer ring (docs/realtime.md): the command inboxes of
// `spacedyn rt` and the records of its live view. Preallocated; push and pop never allocate,
// lock or wait.
#include <atomic>
#include <cstddef>
#include <vector>

namespace spacedyn::rt {

/// Single-producer / single-consumer ring of trivially copyable T, capacity a
/// power of two; push and pop are wait-free (acquire/release indices). When the ring
/// is full, push refuses the new element (the newest is dropped, the queued ones kept).
template <typename T>
class SpscRing {
 public:
  explicit SpscRing(std::size_t capacity_pow2) : slots_(capacity_pow2), mask_(capacity_pow2 - 1) {}
  /// The slot to fill, or nullptr when full (then nothing is pushed).
  T* begin_push() {
    const std::size_t head = head_.load(std::memory_order_relaxed);
    if (head - tail_.load(std::memory_order_acquire) > mask_) return nullptr;
    return &slots_[head & mask_];
  }
  void commit_push() {
    head_.store(head_.load(std::memory_order_relaxed) + 1, std::memory_order_release);
  }
  bool push(const T& x) {
    T* slot = begin_push();
    if (!slot) return false;
    *slot = x;
    commit_push();
    return true;
  }
  /// The oldest element, or nullptr when empty.
  const T* front() const {
    const std::size_t tail = tail_.load(std::memory_order_relaxed);
    if (tail == head_.load(std::memory_order_acquire)) return nullptr;
    return &slots_[tail & mask_];
  }
  void pop() { tail_.store(tail_.load(std::memory_order_relaxed) + 1, std::memory_order_release); }
  std::size_t capacity() const { return mask_ + 1; }

 private:
  std::vector<T> slots_;
  std::size_t mask_;
  alignas(64) std::atomic<std::size_t> head_{0};
  alignas(64) std::atomic<std::size_t> tail_{0};
};

}  // namespace spacedyn::rt

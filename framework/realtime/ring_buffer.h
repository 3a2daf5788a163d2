// A lock-free single-producer / single-consumer ring of fixed-width records of doubles.
// The real-time loop is the producer, a writer thread the consumer. Neither side ever waits for
// the other: a full ring makes try_push fail (the caller counts the loss), an empty ring makes
// front return nullptr. All storage is allocated by the constructor; pushing and popping
// allocate nothing and take no lock.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstring>
#include <stdexcept>
#include <vector>

namespace rigflow::realtime {

class RecordRing {
 public:
  // `capacity` records of `record_width` doubles each. One slot is kept free to tell a full
  // ring from an empty one, so capacity + 1 slots are allocated.
  RecordRing(std::size_t capacity, std::size_t record_width)
      : slots_(capacity + 1), width_(record_width), storage_((capacity + 1) * record_width) {
    if (capacity == 0) throw std::invalid_argument("ring buffer capacity must be positive");
  }
  RecordRing(const RecordRing&) = delete;
  RecordRing& operator=(const RecordRing&) = delete;

  std::size_t capacity() const { return slots_ - 1; }
  std::size_t record_width() const { return width_; }

  // Producer side: copies one record in. False if the ring is full (nothing is written).
  bool try_push(const double* record) {
    const std::size_t head = head_.load(std::memory_order_relaxed);
    const std::size_t next = head + 1 == slots_ ? 0 : head + 1;
    if (next == tail_.load(std::memory_order_acquire)) return false;
    std::memcpy(storage_.data() + head * width_, record, width_ * sizeof(double));
    head_.store(next, std::memory_order_release);  // publishes the record to the consumer
    return true;
  }

  // Consumer side: the oldest record, or nullptr if the ring is empty. Valid until pop().
  const double* front() const {
    const std::size_t tail = tail_.load(std::memory_order_relaxed);
    if (tail == head_.load(std::memory_order_acquire)) return nullptr;
    return storage_.data() + tail * width_;
  }
  void pop() {
    const std::size_t tail = tail_.load(std::memory_order_relaxed);
    tail_.store(tail + 1 == slots_ ? 0 : tail + 1, std::memory_order_release);
  }

  // Records waiting to be consumed (approximate while the other side is running).
  std::size_t size() const {
    const std::size_t head = head_.load(std::memory_order_acquire);
    const std::size_t tail = tail_.load(std::memory_order_acquire);
    return head >= tail ? head - tail : head + slots_ - tail;
  }

 private:
  const std::size_t slots_;
  const std::size_t width_;
  std::vector<double> storage_;
  // On separate cache lines so producer and consumer do not false-share.
  alignas(64) std::atomic<std::size_t> head_{0};  // next slot the producer writes
  alignas(64) std::atomic<std::size_t> tail_{0};  // next slot the consumer reads
};

}  // namespace rigflow::realtime

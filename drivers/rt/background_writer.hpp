// BackgroundWriter<Record>: hands records from a cyclic (real-time) loop to
// a writer thread, so that the loop never formats text, never allocates and
// never waits on a file system (a log on NFS, 9p or a busy disk can block a
// write() for 100 ms: longer than the drives' SYNC supervision).
//
// A bounded single-producer / single-consumer ring: push() copies the record
// into a slot and publishes it with one release store; the writer thread
// polls every `poll_period` (so push() makes no system call either) and
// hands each record to the sink in order. A full ring is never waited on:
// the record is dropped and counted, and dropped() says how many, so a
// caller can report an incomplete log instead of losing rows silently.
//
// A sink that throws ends the writing: the records after it are counted as
// dropped and failed() is true.
// One thread may call push(); the sink runs on the writer thread only.
// finish() (also run by the destructor) writes what is left and joins.
#pragma once

#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <thread>
#include <utility>
#include <vector>

#include "drivers/error/error.hpp"

namespace hil::rt {

template <typename Record>
class BackgroundWriter {
 public:
  /// Called on the writer thread for each record, in push order.
  using Sink = std::function<void(const Record&)>;
  /// Called on the writer thread after each batch (e.g. fflush); may be empty.
  using BatchEnd = std::function<void()>;

  /// `capacity` records are allocated here, once (>= 2).
  BackgroundWriter(std::size_t capacity, Sink sink, BatchEnd batch_end = {},
                   std::chrono::milliseconds poll_period = std::chrono::milliseconds(10))
      : slots_(capacity), sink_(std::move(sink)), batch_end_(std::move(batch_end)), poll_period_(poll_period) {
    if (capacity < 2) throw Error(Errc::kConfig, "BackgroundWriter: capacity must be >= 2");
    if (!sink_) throw Error(Errc::kConfig, "BackgroundWriter: no sink");
    thread_ = std::thread([this] { run(); });
  }
  ~BackgroundWriter() { finish(); }
  BackgroundWriter(const BackgroundWriter&) = delete;
  BackgroundWriter& operator=(const BackgroundWriter&) = delete;

  /// Queues a copy of `r`. Never blocks or allocates (for a trivially
  /// copyable Record). Returns false, and counts the record as dropped, when
  /// the ring is full or finish() has run.
  bool push(const Record& r) noexcept {
    const std::uint64_t head = head_.load(std::memory_order_relaxed);
    if (stopped_.load(std::memory_order_relaxed) ||
        head - tail_.load(std::memory_order_acquire) >= slots_.size()) {
      dropped_.fetch_add(1, std::memory_order_relaxed);
      return false;
    }
    slots_[head % slots_.size()] = r;
    head_.store(head + 1, std::memory_order_release);
    return true;
  }

  /// Writes everything queued, stops the thread and joins it. Idempotent;
  /// not for the cyclic loop (it waits for the sink).
  void finish() noexcept {
    if (!thread_.joinable()) return;
    stopped_.store(true, std::memory_order_relaxed);
    stop_.store(true, std::memory_order_release);
    thread_.join();
  }

  /// Records that did not fit (or came after finish()).
  std::uint64_t dropped() const noexcept { return dropped_.load(std::memory_order_relaxed); }
  /// Records taken from the ring so far (written, or dropped after a failure).
  std::uint64_t written() const noexcept { return tail_.load(std::memory_order_acquire); }
  std::size_t capacity() const noexcept { return slots_.size(); }
  /// True once the sink (or batch end) threw: later records are dropped.
  bool failed() const noexcept { return failed_.load(std::memory_order_relaxed); }

 private:
  // Hands every published record to the sink (or, after the sink threw,
  // counts it as dropped); true if there was any.
  bool drain() noexcept {
    std::uint64_t tail = tail_.load(std::memory_order_relaxed);
    const std::uint64_t head = head_.load(std::memory_order_acquire);
    if (tail == head) return false;
    for (; tail != head; ++tail) {
      if (!failed_.load(std::memory_order_relaxed)) {
        try {
          sink_(slots_[tail % slots_.size()]);
        } catch (...) {  // kept: the writer thread's sink (file I/O), not a send; it stops writing
          failed_.store(true, std::memory_order_relaxed);
        }
      }
      if (failed_.load(std::memory_order_relaxed)) dropped_.fetch_add(1, std::memory_order_relaxed);
      tail_.store(tail + 1, std::memory_order_release);  // the slot may be reused now
    }
    if (batch_end_ && !failed_.load(std::memory_order_relaxed)) {
      try {
        batch_end_();
      } catch (...) {  // kept: as for the sink above
        failed_.store(true, std::memory_order_relaxed);
      }
    }
    return true;
  }

  void run() noexcept {
    while (!stop_.load(std::memory_order_acquire)) {
      if (!drain()) std::this_thread::sleep_for(poll_period_);
    }
    drain();  // what was pushed before finish()
  }

  std::vector<Record> slots_;
  Sink sink_;
  BatchEnd batch_end_;
  std::chrono::milliseconds poll_period_;
  std::atomic<std::uint64_t> head_{0};  // next slot the producer fills
  std::atomic<std::uint64_t> tail_{0};  // next slot the writer reads
  std::atomic<std::uint64_t> dropped_{0};
  std::atomic<bool> stop_{false};
  std::atomic<bool> stopped_{false};
  std::atomic<bool> failed_{false};
  std::thread thread_;
};

}  // namespace hil::rt

#pragma once
// The memory the rig connections' open points may hold between them: a point is
// buffered whole until its end (the reduction needs every revolution), so without a
// cap a few connections that never end a point could take the daemon's memory.
// Thread-safe; a reservation is refused, never waited for.
#include <atomic>
#include <cstddef>

namespace rotary::runs {

class OpenPointBudget {
 public:
  explicit OpenPointBudget(std::size_t cap_bytes) : cap_(cap_bytes) {}
  OpenPointBudget(const OpenPointBudget&) = delete;
  OpenPointBudget& operator=(const OpenPointBudget&) = delete;

  [[nodiscard]] bool reserve(std::size_t bytes) {
    std::size_t used = used_.load(std::memory_order_relaxed);
    do {
      if (bytes > cap_ - used) return false;  // used ≤ cap always holds
    } while (!used_.compare_exchange_weak(used, used + bytes, std::memory_order_relaxed));
    return true;
  }
  void release(std::size_t bytes) { used_.fetch_sub(bytes, std::memory_order_relaxed); }
  [[nodiscard]] std::size_t used() const { return used_.load(std::memory_order_relaxed); }
  [[nodiscard]] std::size_t cap() const { return cap_; }

 private:
  const std::size_t cap_;
  std::atomic<std::size_t> used_{0};
};

}  // namespace rotary::runs

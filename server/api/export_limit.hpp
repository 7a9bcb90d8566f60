#pragma once
// How many exports may stream at once. Each holds a database connection (its own
// snapshot and page cache) and a handler-pool thread per piece for as long as its
// client takes to download: unbounded, a burst of them took the daemon's memory
// and descriptors. Beyond the limit an export is answered 503 with Retry-After.
#include <atomic>
#include <cstddef>
#include <memory>

namespace rotary::api {

class ExportLimit {
 public:
  explicit ExportLimit(std::size_t max_concurrent) : max_(max_concurrent) {}

  // A place for one export, released when the last copy of it goes; null when full.
  std::shared_ptr<void> try_acquire() {
    std::size_t n = active_.load();
    do {
      if (n >= max_) return nullptr;
    } while (!active_.compare_exchange_weak(n, n + 1));
    return {this, [](ExportLimit* self) { --self->active_; }};
  }
  [[nodiscard]] std::size_t active() const { return active_.load(); }
  [[nodiscard]] std::size_t max() const { return max_; }

 private:
  const std::size_t max_;
  std::atomic<std::size_t> active_{0};
};

}  // namespace rotary::api

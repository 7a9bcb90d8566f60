#pragma once
// Prometheus metrics of the HTTP API: requests by route, method and status, a latency
// histogram, and gauges supplied when the metrics are rendered. Each thread counts
// into a shard of its own, so that observing a request takes no contended lock.
#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <tuple>
#include <vector>

namespace rotary::api {

class Metrics {
 public:
  static constexpr std::array<double, 14> latency_buckets_s = {0.0005, 0.001, 0.0025, 0.005, 0.01, 0.025, 0.05,
                                                               0.1,    0.25,  0.5,    1.0,   2.5,  5.0,   10.0};

  Metrics();
  Metrics(const Metrics&) = delete;
  Metrics& operator=(const Metrics&) = delete;
  ~Metrics();

  // `route` is the route pattern ("/api/v1/datasets/{id}") so that label values stay few.
  void observe_request(std::string_view route, std::string_view method, int status, double seconds);

  struct Gauge {
    std::string name;
    std::string help;
    double value = 0.0;
  };
  // Text exposition format 0.0.4.
  [[nodiscard]] std::string render(const std::vector<Gauge>& gauges) const;

 private:
  using RequestKey = std::tuple<std::string, std::string, int>;
  struct Shard {
    std::mutex mutex;  // taken by its own thread, and by render()
    std::map<RequestKey, std::uint64_t, std::less<>> requests;
    std::array<std::uint64_t, latency_buckets_s.size() + 1> buckets{};  // the last one is +Inf
    double sum_s = 0.0;
  };
  Shard& local_shard();

  std::uint64_t id_;  // tells this instance's shards from another's in thread-local storage
  mutable std::mutex shards_mutex_;
  std::vector<std::unique_ptr<Shard>> shards_;
};

}  // namespace rotary::api

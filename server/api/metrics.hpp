#pragma once
// Prometheus metrics of the HTTP API: requests by route, method and status, a latency
// histogram, and gauges supplied when the metrics are rendered.
#include <array>
#include <atomic>
#include <cstdint>
#include <map>
#include <mutex>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

namespace rotary::api {

class Metrics {
 public:
  static constexpr std::array<double, 14> latency_buckets_s = {0.0005, 0.001, 0.0025, 0.005, 0.01, 0.025, 0.05,
                                                               0.1,    0.25,  0.5,    1.0,   2.5,   5.0,  10.0};

  // `route` is the route pattern ("/api/v1/datasets/{id}") so that label values stay few.
  void observe_request(const std::string& route, std::string_view method, int status, double seconds);

  struct Gauge {
    std::string name;
    std::string help;
    double value = 0.0;
  };
  // Text exposition format 0.0.4.
  [[nodiscard]] std::string render(const std::vector<Gauge>& gauges) const;

 private:
  mutable std::mutex mutex_;
  std::map<std::tuple<std::string, std::string, int>, std::uint64_t> requests_;
  std::array<std::uint64_t, latency_buckets_s.size()> bucket_counts_{};
  std::uint64_t count_ = 0;
  double sum_s_ = 0.0;
};

}  // namespace rotary::api

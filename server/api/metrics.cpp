#include "server/api/metrics.hpp"

#include <atomic>
#include <unordered_map>

#include "analysis/text/number_text.hpp"

namespace rotary::api {
namespace {

// Label values escape backslash, quote and newline.
void append_label_value(std::string& out, std::string_view v) {
  for (char c : v) {
    if (c == '\\' || c == '"') {
      out += '\\';
      out += c;
    } else if (c == '\n') {
      out += "\\n";
    } else {
      out += c;
    }
  }
}

std::atomic<std::uint64_t> next_metrics_id{1};

}  // namespace

Metrics::Metrics() : id_(next_metrics_id.fetch_add(1)) {}
Metrics::~Metrics() = default;

Metrics::Shard& Metrics::local_shard() {
  // Keyed by instance id, not address: a later Metrics at the same address must not
  // find a dead instance's shard.
  thread_local std::unordered_map<std::uint64_t, Shard*> mine;
  auto it = mine.find(id_);
  if (it != mine.end()) return *it->second;
  std::lock_guard lock(shards_mutex_);
  shards_.push_back(std::make_unique<Shard>());
  mine.emplace(id_, shards_.back().get());
  return *shards_.back();
}

void Metrics::observe_request(std::string_view route, std::string_view method, int status, double seconds) {
  Shard& s = local_shard();
  std::lock_guard lock(s.mutex);
  const auto key = std::tuple{route, method, status};
  auto it = s.requests.find(key);
  if (it == s.requests.end()) it = s.requests.emplace(RequestKey{route, method, status}, 0).first;
  ++it->second;
  std::size_t b = 0;
  while (b < latency_buckets_s.size() && seconds > latency_buckets_s[b]) ++b;
  ++s.buckets[b];
  s.sum_s += seconds;
}

std::string Metrics::render(const std::vector<Gauge>& gauges) const {
  using analysis::append_shortest;
  std::map<RequestKey, std::uint64_t> requests;
  std::array<std::uint64_t, latency_buckets_s.size() + 1> buckets{};
  double sum_s = 0.0;
  {
    std::lock_guard lock(shards_mutex_);
    for (const auto& shard : shards_) {
      std::lock_guard shard_lock(shard->mutex);
      for (const auto& [k, n] : shard->requests) requests[k] += n;
      for (std::size_t i = 0; i < buckets.size(); ++i) buckets[i] += shard->buckets[i];
      sum_s += shard->sum_s;
    }
  }
  std::string out;
  out += "# HELP rotary_http_requests_total HTTP requests answered, by route pattern, method and status.\n";
  out += "# TYPE rotary_http_requests_total counter\n";
  for (const auto& [key, n] : requests) {
    const auto& [route, method, status] = key;
    out += "rotary_http_requests_total{route=\"";
    append_label_value(out, route);
    out += "\",method=\"" + method + "\",status=\"" + std::to_string(status) + "\"} " + std::to_string(n) + "\n";
  }
  out += "# HELP rotary_http_request_duration_seconds Time from a request's headers to its response.\n";
  out += "# TYPE rotary_http_request_duration_seconds histogram\n";
  std::uint64_t cumulative = 0;
  for (std::size_t i = 0; i < latency_buckets_s.size(); ++i) {
    cumulative += buckets[i];
    out += "rotary_http_request_duration_seconds_bucket{le=\"";
    append_shortest(out, latency_buckets_s[i]);
    out += "\"} " + std::to_string(cumulative) + "\n";
  }
  cumulative += buckets.back();
  out += "rotary_http_request_duration_seconds_bucket{le=\"+Inf\"} " + std::to_string(cumulative) + "\n";
  out += "rotary_http_request_duration_seconds_sum ";
  append_shortest(out, sum_s);
  out += "\nrotary_http_request_duration_seconds_count " + std::to_string(cumulative) + "\n";
  for (const auto& g : gauges) {
    out += "# HELP " + g.name + " " + g.help + "\n# TYPE " + g.name + " gauge\n" + g.name + " ";
    append_shortest(out, g.value);
    out += "\n";
  }
  return out;
}

}  // namespace rotary::api

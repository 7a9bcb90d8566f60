#include "server/api/metrics.hpp"

#include "analysis/number_text.hpp"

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

}  // namespace

void Metrics::observe_request(const std::string& route, std::string_view method, int status, double seconds) {
  std::lock_guard lock(mutex_);
  ++requests_[{route, std::string(method), status}];
  for (std::size_t i = 0; i < latency_buckets_s.size(); ++i) {
    if (seconds <= latency_buckets_s[i]) {
      ++bucket_counts_[i];
      break;
    }
  }
  ++count_;
  sum_s_ += seconds;
}

std::string Metrics::render(const std::vector<Gauge>& gauges) const {
  using analysis::append_shortest;
  std::string out;
  std::lock_guard lock(mutex_);
  out += "# HELP rotary_http_requests_total HTTP requests answered, by route pattern, method and status.\n";
  out += "# TYPE rotary_http_requests_total counter\n";
  for (const auto& [key, n] : requests_) {
    const auto& [route, method, status] = key;
    out += "rotary_http_requests_total{route=\"";
    append_label_value(out, route);
    out += "\",method=\"" + method + "\",status=\"" + std::to_string(status) + "\"} " + std::to_string(n) + "\n";
  }
  out += "# HELP rotary_http_request_duration_seconds Time from a request's headers to its response.\n";
  out += "# TYPE rotary_http_request_duration_seconds histogram\n";
  std::uint64_t cumulative = 0;
  for (std::size_t i = 0; i < latency_buckets_s.size(); ++i) {
    cumulative += bucket_counts_[i];
    out += "rotary_http_request_duration_seconds_bucket{le=\"";
    append_shortest(out, latency_buckets_s[i]);
    out += "\"} " + std::to_string(cumulative) + "\n";
  }
  out += "rotary_http_request_duration_seconds_bucket{le=\"+Inf\"} " + std::to_string(count_) + "\n";
  out += "rotary_http_request_duration_seconds_sum ";
  append_shortest(out, sum_s_);
  out += "\nrotary_http_request_duration_seconds_count " + std::to_string(count_) + "\n";
  for (const auto& g : gauges) {
    out += "# HELP " + g.name + " " + g.help + "\n# TYPE " + g.name + " gauge\n" + g.name + " ";
    append_shortest(out, g.value);
    out += "\n";
  }
  return out;
}

}  // namespace rotary::api

// GET /api/v1/events: server-sent events (run state changes, reduced points, ...).
#include "server/api/handler_support.hpp"
#include "server/events/event_hub.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <set>

namespace rotary::api {
namespace {

// A bounded queue per client: this many events behind and it is dropped (it can
// reconnect with Last-Event-ID and get what the hub still keeps).
constexpr std::size_t client_queue_events = 1024;
// ... or this many bytes of event text: a client that asked for predictions with
// their curves (~50 kB each for the GTM) is dropped long before 1024 pile up.
constexpr std::size_t client_queue_bytes = 16U << 20U;

// The event types that have a detailed form (a prediction: with its curves).
constexpr std::array detailed_types{std::string_view{"prediction"}};

std::set<std::string, std::less<>> detail_of(const RouteContext& ctx) {
  std::set<std::string, std::less<>> out;
  const auto q = ctx.query("detail");
  if (!q) return out;
  std::string_view rest = *q;
  for (;;) {
    const auto comma = rest.find(',');
    const auto type = rest.substr(0, comma);
    if (std::find(detailed_types.begin(), detailed_types.end(), type) == detailed_types.end()) {
      throw bad_request(
          "detail: '" + std::string(type) + "' is not an event type with a detailed form (there is: prediction)",
          {{"field", "detail"}});
    }
    out.emplace(type);
    if (comma == std::string_view::npos) return out;
    rest = rest.substr(comma + 1);
  }
}

class SseFeed final : public EventFeed {
 public:
  explicit SseFeed(std::shared_ptr<events::Subscription> sub) : sub_(std::move(sub)) {}
  bool next(std::string& out) override {
    batch_.clear();
    const bool live = sub_->take(batch_);
    for (const auto& e : batch_) {
      // Appended piece by piece: a detailed event (~50 kB) is copied once, not
      // through a temporary string first.
      out.append("id: ").append(std::to_string(e.id)).append("\nevent: ").append(e.type);
      out.append("\ndata: ").append(e.text()).append("\n\n");
    }
    if (!live && sub_->dropped()) out += "event: dropped\ndata: {\"reason\":\"the client fell behind\"}\n\n";
    return live;
  }
  void on_ready(std::function<void()> waker) override { sub_->on_ready(std::move(waker)); }
  void close() override { sub_->close(); }

 private:
  std::shared_ptr<events::Subscription> sub_;
  std::vector<events::Event> batch_;
};

Response events_stream(Services& s, const RouteContext& ctx) {
  if (s.events == nullptr) throw ApiError(503, "unavailable", "Service unavailable", "events are not available here");
  std::optional<std::uint64_t> last_seen;
  auto from = ctx.http.header("last-event-id");
  if (!from) from = ctx.query("since");
  if (from) {
    std::uint64_t v = 0;
    const auto res = std::from_chars(from->data(), from->data() + from->size(), v);
    if (res.ec != std::errc{} || res.ptr != from->data() + from->size()) {
      throw bad_request("Last-Event-ID (or since) must be an event id, not '" + std::string(*from) + "'");
    }
    last_seen = v;
  }
  events::SubscriptionOptions options;
  options.max_queue = client_queue_events;
  options.max_queue_bytes = client_queue_bytes;
  options.detail = detail_of(ctx);
  if (ctx.principal) options.owner = ctx.principal->token_id;
  Response r;
  r.content_type = "text/event-stream";
  r.with_header("cache-control", "no-store");
  r.with_header("x-accel-buffering", "no");
  r.events = std::make_shared<SseFeed>(s.events->subscribe(std::move(options), last_seen));
  return r;
}

}  // namespace

void add_event_routes(std::vector<Route>& routes) {
  routes.push_back({Method::get, "/api/v1/events", Permission::any_role(), 0,
                    "Server-sent events: run state changes and reduced points", events_stream});
}

}  // namespace rotary::api

// Flying the trainer (issue 17, docs/TRAINER_SESSIONS.md): real-time sessions whose
// sockets are opened with one-time tickets, the instructor's list, watch, freeze and
// reset, and the end. The sessions themselves are the SessionService's; here the
// requests are read and the answers written.
#include <boost/json/parse.hpp>

#include "server/api/handler_support.hpp"
#include "server/api/json_input.hpp"
#include "server/api/services.hpp"
#include "server/json/field_reader.hpp"
#include "server/json/json_text.hpp"
#include "server/store/require.hpp"
#include "server/store/store.hpp"
#include "server/store/trainer_session_repository.hpp"
#include "server/trainers/session_service.hpp"
#include "server/trainers/trainer_card_json.hpp"
#include "server/trainers/trainer_flight_request.hpp"

namespace rotary::api {
namespace {

using store::Id;
using trainers::SessionService;

constexpr int ticket_ttl_s = 30;
constexpr std::int64_t ended_listed = 50;

SessionService& sessions(Services& s) {
  if (s.sessions == nullptr) {
    throw ApiError(503, "unavailable", "Service unavailable", "trainer sessions are not available here");
  }
  return *s.sessions;
}

// The api's face of a session's socket (as SseFeed is of an event subscription).
class SessionSocket final : public SocketPeer {
 public:
  explicit SessionSocket(std::shared_ptr<trainers::SessionPeer> p) : peer_(std::move(p)) {}
  void on_open() override { peer_->on_open(); }
  void on_message(std::string_view text) override { peer_->on_message(text); }
  bool next(std::vector<std::string>& out) override { return peer_->next(out); }
  void on_ready(std::function<void()> waker) override { peer_->on_ready(std::move(waker)); }
  void on_close(SocketClose why) override {
    peer_->on_close(why == SocketClose::client_closed ? trainers::PeerGone::closed
                    : why == SocketClose::vanished    ? trainers::PeerGone::vanished
                                                      : trainers::PeerGone::server_stopping);
  }

 private:
  std::shared_ptr<trainers::SessionPeer> peer_;
};

// The card item to practise: a stored card of the trainer, or a generated trainer's own.
std::optional<trainers::SessionCardItem> card_of(store::Connection& c, const store::TrainerRecord& trainer,
                                                 json::FieldReader& r) {
  const auto* v = r.optional_value("card");
  if (v == nullptr || v->is_null()) return std::nullopt;
  json::FieldReader k(*v, "card");
  const auto* id = k.optional_value("card_id");
  const std::string item = k.string("item");
  std::string text;
  boost::json::value card_id;
  if (id != nullptr && id->is_string() && id->as_string() == "generated") {
    if (!trainer.card_json) throw json::FieldError("card.card_id", "this trainer has no generated card");
    text = *trainer.card_json;
    card_id = "generated";
  } else {
    const Id cid = k.integer("card_id");
    const auto rec = store::find_trainer_card(c, cid);
    if (!rec || rec->trainer_id != trainer.id) {
      throw json::FieldError("card.card_id",
                             "trainer " + std::to_string(trainer.id) + " has no card " + std::to_string(cid));
    }
    text = rec->card_json;
    card_id = cid;
  }
  k.finish();
  return trainers::card_item_of(std::move(card_id), trainers::read_trainer_card(json::parse_json_text(text)), item);
}

// The request read into a session's setup: the card item's flight gives the start
// and loading the request does not.
trainers::SessionSetup read_setup(store::Connection& c, const boost::json::value& body, const RouteContext& ctx) {
  json::FieldReader r(body, "");
  const Id trainer_id = r.integer("trainer_id");
  auto trainer = trainers::load_trainer(c, trainer_id, "trainer_id");
  trainers::SessionSetup s;
  s.trainer_id = trainer_id;
  s.aircraft_id = trainer.record.aircraft_id;
  s.trainer_name = trainer.record.name;
  s.card = card_of(c, trainer.record, r);
  auto& in = s.inputs;
  in.parameters = trainer.document.parameters;
  in.sixdof = trainer.sixdof;
  if (s.card) {
    const auto& flight = s.card->card.flights.at(s.card->flight);
    in.start = flight.start;
    in.loading = flight.loading;
  }
  const auto seed = r.optional_integer("seed").value_or(1);
  if (seed < 0) throw json::FieldError("seed", "must not be negative");
  in.seed = static_cast<std::uint64_t>(seed);
  if (const auto* l = r.optional_value("loading")) in.loading = trainers::read_loading(*l, "loading");
  if (const auto* st = r.optional_value("start")) in.start = trainers::read_start(*st, "start");
  in.frame_hz = ranged(r, "frame_hz", 60.0, 10.0, 120.0);
  r.finish();
  if (ctx.principal)
    s.pilot = {ctx.principal->token_id, ctx.principal->name, std::string(store::role_name(ctx.principal->role))};
  return s;
}

std::string stream_path(Id id, std::string_view kind, const std::string& ticket) {
  return "/api/v1/trainer-sessions/" + std::to_string(id) + "/" + std::string(kind) + "?ticket=" + ticket;
}

// A session as the routes show it: the stored record, with the live state when it is live.
boost::json::object session_view(const store::TrainerSessionRecord& r, const std::optional<trainers::LiveStatus>& l) {
  boost::json::object o{{"id", r.id}, {"trainer_id", r.trainer_id}};
  const auto setup = boost::json::parse(r.setup_json);
  for (const auto& kv : setup.as_object()) o[kv.key()] = kv.value();
  o["state"] = store::name(l ? l->state : r.state);
  o["t_s"] = l ? boost::json::value(l->t_s) : nullptr;
  o["phase"] = l ? boost::json::value(l->phase) : nullptr;
  o["frozen"] = l && l->frozen;
  o["watchers"] = l ? l->watchers : 0;
  o["created_at"] = r.created_at;
  o["ended_at"] = json::or_null(r.ended_at);
  o["end_reason"] = json::or_null(r.end_reason);
  o["simulation_id"] = json::or_null(r.simulation_id);
  o["verdict"] = r.verdict_json ? boost::json::parse(*r.verdict_json) : boost::json::value(nullptr);
  return o;
}

boost::json::object view_of(Services& s, Id id) {
  const auto live = sessions(s).status(id);
  const auto rec = s.store.read(
      [&](store::Connection& c) { return store::require(store::find_trainer_session(c, id), "trainer session", id); });
  return session_view(rec, live);
}

Response create_session(Services& s, const RouteContext& ctx) {
  auto& service = sessions(s);
  const auto body = parse_json_body(ctx.http);
  auto setup = s.store.read([&](store::Connection& c) { return read_setup(c, body, ctx); });
  boost::json::object out{{"trainer_id", setup.trainer_id}, {"frame_hz", setup.inputs.frame_hz}};
  for (const auto& kv : trainers::setup_json(setup)) out[kv.key()] = kv.value();
  SessionService::Created made;
  try {
    made = service.create(std::move(setup));
  } catch (const trainers::TooManySessions& e) {
    throw ApiError(429, "too-many-sessions", "Too many sessions", e.what());
  } catch (const std::invalid_argument& e) {
    throw json::FieldError("start", e.what());
  }
  out["id"] = made.id;
  out["ticket"] = made.ticket;
  out["ticket_expires_in_s"] = ticket_ttl_s;
  out["stream"] = stream_path(made.id, "stream", made.ticket);
  return created(out, "/api/v1/trainer-sessions/" + std::to_string(made.id));
}

Response list_sessions(Services& s, const RouteContext& ctx) {
  auto& service = sessions(s);
  const bool ended = ctx.query("ended").value_or("false") == "true";
  boost::json::array items;
  const auto live = service.live_ids();
  s.store.read([&](store::Connection& c) {
    for (const auto& r : store::recent_trainer_sessions(c, ended ? ended_listed + 16 : 16)) {
      const auto status = service.status(r.id);
      const bool is_live = std::find(live.begin(), live.end(), r.id) != live.end();
      if (is_live || (ended && r.state == store::TrainerSessionState::ended)) items.push_back(session_view(r, status));
    }
  });
  return json_response(200, boost::json::object{{"sessions", std::move(items)}});
}

Response show_session(Services& s, const RouteContext& ctx) { return json_response(200, view_of(s, ctx.id("id"))); }

// A WebSocket upgrade, checked before anything else: a plain GET is told to upgrade.
void require_upgrade(const RouteContext& ctx) {
  const auto upgrade = ctx.http.header("upgrade");
  std::string u(upgrade.value_or(""));
  for (auto& ch : u) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  if (u != "websocket") {
    throw ApiError(426, "upgrade-required", "Upgrade required", "this is a WebSocket: send Upgrade: websocket")
        .with_header("upgrade", "websocket");
  }
}

ApiError refused_ticket() {
  return ApiError(401, "unauthorized", "Unauthorized",
                  "the ticket is wrong, expired or used (POST /api/v1/trainer-sessions gives one, valid 30 s)");
}

// A socket opened with its ticket: the upgrade asked for, then the ticket checked (and
// used up) by `open`, the pilot's or a watcher's.
using OpenSocket = std::shared_ptr<trainers::SessionPeer> (SessionService::*)(Id, std::string_view);
Response open_socket(Services& s, const RouteContext& ctx, OpenSocket open) {
  require_upgrade(ctx);
  auto peer = (sessions(s).*open)(ctx.id("id"), ctx.query("ticket").value_or(""));
  if (!peer) throw refused_ticket();
  Response r;
  r.status = 101;
  r.content_type.clear();
  r.socket = std::make_shared<SessionSocket>(std::move(peer));
  return r;
}

Response pilot_stream(Services& s, const RouteContext& ctx) { return open_socket(s, ctx, &SessionService::open_pilot); }

Response watch_ticket(Services& s, const RouteContext& ctx) {
  const Id id = ctx.id("id");
  std::optional<std::string> ticket;
  try {
    ticket = sessions(s).watch_ticket(id);
  } catch (const trainers::TooManySessions& e) {
    throw ApiError(429, "too-many-watchers", "Too many watchers", e.what());
  }
  if (!ticket) {
    (void)view_of(s, id);  // 404 when there is no such session
    throw conflict("trainer session " + std::to_string(id) + " is not live");
  }
  return created(
      {{"ticket", *ticket}, {"ticket_expires_in_s", ticket_ttl_s}, {"stream", stream_path(id, "watch", *ticket)}},
      "/api/v1/trainer-sessions/" + std::to_string(id));
}

Response watch_stream(Services& s, const RouteContext& ctx) {
  return open_socket(s, ctx, &SessionService::open_watcher);
}

Response freeze(Services& s, const RouteContext& ctx) {
  const Id id = ctx.id("id");
  const auto body = parse_json_body(ctx.http);
  json::FieldReader r(body, "");
  const auto* v = r.optional_value("frozen");
  if (v == nullptr || !v->is_bool()) throw json::FieldError("frozen", "must be true or false");
  r.finish();
  if (!sessions(s).freeze(id, v->as_bool())) {
    (void)view_of(s, id);
    throw conflict("trainer session " + std::to_string(id) + " is not flying");
  }
  return json_response(200, view_of(s, id));
}

Response reset(Services& s, const RouteContext& ctx) {
  const Id id = ctx.id("id");
  switch (sessions(s).reset(id)) {
    case SessionService::ResetOutcome::reset:
      return json_response(200, view_of(s, id));
    case SessionService::ResetOutcome::no_entry:
      throw conflict("trainer session " + std::to_string(id) + " has not departed yet: there is no spin entry");
    case SessionService::ResetOutcome::not_live:
      break;
  }
  (void)view_of(s, id);
  throw conflict("trainer session " + std::to_string(id) + " is not flying");
}

// Its pilot, or an instructor.
Response end(Services& s, const RouteContext& ctx) {
  const Id id = ctx.id("id");
  const auto rec = s.store.read(
      [&](store::Connection& c) { return store::require(store::find_trainer_session(c, id), "trainer session", id); });
  const auto before = session_view(rec, sessions(s).status(id));
  const bool instructor = ctx.principal && (ctx.principal->role == role_admin || ctx.principal->role == role_operator);
  if (!instructor && !(ctx.principal && rec.token_id == ctx.principal->token_id)) {
    throw ApiError(403, "forbidden", "Forbidden", "only the session's pilot or an instructor may end it");
  }
  switch (sessions(s).end(id, trainers::SessionEnd::ended)) {
    case SessionService::EndOutcome::kept:
      return json_response(200, view_of(s, id));
    case SessionService::EndOutcome::ending:  // not kept yet: the session's record will say when
      return json_response(202, view_of(s, id));
    case SessionService::EndOutcome::not_live:
      break;
  }
  throw conflict("trainer session " + std::to_string(id) + " has ended already", {{"session", before}});
}

}  // namespace

void add_trainer_session_routes(std::vector<Route>& routes) {
  const auto any = Permission::any_role();
  const auto instructors = Permission::only({role_operator, role_admin});
  // The sockets are opened with a ticket (a browser cannot send a bearer token on a
  // WebSocket): public routes, the ticket checked before the upgrade.
  const auto ticket = Permission::public_access();
  const std::string s = "/api/v1/trainer-sessions";
  routes.push_back({Method::post, s, any, default_body_limit, "Start a real-time trainer session", create_session});
  routes.push_back({Method::get, s, any, 0, "Live trainer sessions (and the last ended: ?ended=true)", list_sessions});
  routes.push_back({Method::get, s + "/{id}", any, 0, "A trainer session", show_session});
  routes.push_back({Method::get, s + "/{id}/stream", ticket, 0, "The pilot's WebSocket (?ticket=)", pilot_stream});
  routes.push_back({Method::post, s + "/{id}/watch", instructors, 0, "A ticket to watch a session", watch_ticket});
  routes.push_back({Method::get, s + "/{id}/watch", ticket, 0, "A read-only WebSocket (?ticket=)", watch_stream});
  routes.push_back({Method::post, s + "/{id}/freeze", instructors, default_body_limit, "Freeze or unfreeze", freeze});
  routes.push_back({Method::post, s + "/{id}/reset", instructors, 0, "Reset to the spin's entry", reset});
  routes.push_back({Method::post, s + "/{id}/end", any, 0, "End a session (its pilot, or an instructor)", end});
}

}  // namespace rotary::api

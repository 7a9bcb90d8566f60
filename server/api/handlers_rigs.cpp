// Rigs: their balance calibrations, and their registration — the secret a rig
// proves on the rig port (acquisition/rig_auth.hpp), shown once and stored only as
// its stored key.
#include <Eigen/SVD>

#include <boost/json/parse.hpp>
#include <boost/json/serialize.hpp>

#include <algorithm>
#include <cmath>

#include "acquisition/balance.hpp"
#include "acquisition/rig_auth.hpp"
#include "server/api/handler_support.hpp"
#include "server/runs/run_manager.hpp"
#include "server/store/run_repository.hpp"
#include "server/store/store.hpp"
#include "server/store/token_repository.hpp"

namespace rotary::api {
namespace {

using store::Connection;
namespace acq = acquisition;

boost::json::object rig_json(const store::RigRecord& r) {
  boost::json::object o{{"id", r.id},
                        {"calibration", boost::json::parse(r.calibration_json)},
                        {"saturation_mv_v", r.saturation_mv_v},
                        {"updated_at", r.updated_at},
                        {"registered", r.secret_set_at.has_value()}};
  o["secret_set_at"] = r.secret_set_at ? boost::json::value(*r.secret_set_at) : boost::json::value(nullptr);
  return o;
}

Response list_rigs(Services& s, const RouteContext&) {
  return s.store.read([](Connection& c) {
    boost::json::array items;
    for (const auto& r : store::list_rigs(c)) items.push_back(rig_json(r));
    return json_response(200, boost::json::object{{"rigs", std::move(items)}});
  });
}

acq::Matrix6 read_matrix6(json::FieldReader& r, std::string_view key) {
  const auto* v = r.optional_value(key);
  if (v == nullptr || !v->is_array() || v->get_array().size() != 6) {
    throw json::FieldError(r.path_of(key), "must be six rows of six numbers");
  }
  acq::Matrix6 m;
  for (std::size_t i = 0; i < 6; ++i) {
    const auto& row = v->get_array()[i];
    if (!row.is_array() || row.get_array().size() != 6) {
      throw json::FieldError(r.path_of(key) + "[" + std::to_string(i) + "]", "must be a row of six numbers");
    }
    for (std::size_t j = 0; j < 6; ++j) {
      const auto& e = row.get_array()[j];
      if (!e.is_number() || !std::isfinite(e.to_number<double>())) {
        throw json::FieldError(r.path_of(key) + "[" + std::to_string(i) + "][" + std::to_string(j) + "]",
                               "must be a finite number");
      }
      m(static_cast<int>(i), static_cast<int>(j)) = e.to_number<double>();
    }
  }
  return m;
}

Response put_rig_calibration(Services& s, const RouteContext& ctx) {
  const std::string& rig = ctx.param("id");
  if (!valid_rig_id(rig)) throw not_found("no rig '" + rig + "'");
  const auto body = parse_json_body(ctx.http);
  json::FieldReader r(body, "");
  acq::BalanceCalibration cal;
  cal.interactions = read_matrix6(r, "interactions");
  cal.second_order = r.has("second_order") ? read_matrix6(r, "second_order") : acq::Matrix6::Zero();
  const acq::RigCharacteristics simulated;
  const double saturation = ranged<double>(r, "saturation_mv_v", simulated.saturation_mv_v, 0.01, 100.0);
  r.finish();
  // An interaction matrix that cannot be inverted is no calibration.
  const Eigen::JacobiSVD<acq::Matrix6> svd(cal.interactions);
  const double cond = svd.singularValues()(0) / svd.singularValues()(5);
  if (!std::isfinite(cond) || cond > 1e8) {
    throw json::FieldError("interactions", "is singular or nearly so (condition number " + std::to_string(cond) + ")");
  }
  const std::string json = boost::json::serialize(acq::to_json(cal));
  const auto rec = s.store.write([&](Connection& c) {
    store::get_or_create_rig(c, rig, json, saturation);
    store::update_rig(c, rig, json, saturation);
    store::append_audit(c, audit_entry(ctx, "rig.calibrate", "rigs/" + rig, {{"saturation_mv_v", saturation}}));
    return *store::find_rig(c, rig);
  });
  return json_response(200, rig_json(rec));
}

// The rig with a new secret; the answer is the only place the secret ever appears.
Response secret_response(int status, const store::RigRecord& rec, const std::string& secret) {
  auto body = rig_json(rec);
  body["secret"] = secret;
  body["note"] =
      "Shown once: give it to the rig (rotary-rig-sim --secret-file FILE). Only a key derived from it is stored.";
  Response r = status == 201 ? created(body, "/api/v1/rigs/" + rec.id) : json_response(status, body);
  r.with_header("cache-control", "no-store");
  return r;
}

Response register_rig(Services& s, const RouteContext& ctx) {
  const auto body = parse_json_body(ctx.http);
  json::FieldReader r(body, "");
  const std::string rig = r.string("id");
  r.finish();
  if (!valid_rig_id(rig)) throw json::FieldError("id", "must be 1 to 64 letters, digits, '-', '_' or '.'");
  const std::string secret = acq::generate_rig_secret();
  const auto rec = s.store.write([&](Connection& c) {
    if (store::rig_stored_key(c, rig)) {
      throw ApiError(409, "conflict", "Conflict",
                     "rig '" + rig + "' is registered already; POST /api/v1/rigs/" + rig +
                         "/secret issues it a new secret (the old one then stops working)");
    }
    runs::ensure_rig(c, rig);
    store::set_rig_stored_key(c, rig, acq::stored_key_hex(secret));
    store::append_audit(c, audit_entry(ctx, "rig.register", "rigs/" + rig));
    return *store::find_rig(c, rig);
  });
  return secret_response(201, rec, secret);
}

Response new_rig_secret(Services& s, const RouteContext& ctx) {
  const std::string& rig = ctx.param("id");
  const std::string secret = acq::generate_rig_secret();
  const auto rec = s.store.write([&](Connection& c) {
    if (!store::find_rig(c, rig)) throw store::NotFound("rig '" + rig + "' does not exist");
    store::set_rig_stored_key(c, rig, acq::stored_key_hex(secret));
    store::append_audit(c, audit_entry(ctx, "rig.secret", "rigs/" + rig));
    return *store::find_rig(c, rig);
  });
  return secret_response(200, rec, secret);
}

}  // namespace

bool valid_rig_id(const std::string& id) {
  return !id.empty() && id.size() <= 64 && std::all_of(id.begin(), id.end(), [](unsigned char c) {
    return std::isalnum(c) || c == '-' || c == '_' || c == '.';
  });
}

void add_rig_routes(std::vector<Route>& routes) {
  const auto ops = Permission::only({role_operator});
  const auto admins = Permission::only({role_admin});
  const auto any = Permission::any_role();
  routes.push_back(
      {Method::get, "/api/v1/rigs", any, 0, "Rigs, their balance calibrations and registration", list_rigs});
  routes.push_back({Method::post, "/api/v1/rigs", admins, default_body_limit,
                    "Register a rig: its secret for the rig port, shown once", register_rig});
  routes.push_back({Method::post, "/api/v1/rigs/{id}/secret", admins, 0,
                    "Issue a registered rig a new secret (the old one stops working)", new_rig_secret});
  routes.push_back({Method::put, "/api/v1/rigs/{id}/calibration", ops, default_body_limit,
                    "Replace a rig's balance calibration", put_rig_calibration});
}

}  // namespace rotary::api

#include "server/store/buildup_cursor.hpp"

#include "server/store/dataset_repository.hpp"
#include "server/store/test_point_columns.hpp"

#include <array>
#include <cmath>
#include <string>

namespace rotary::store {
namespace {

// The filter's WHERE clause; parameters ?1 … ?5 bound by bind_filter. NULL means
// "any", and the configurations list travels as JSON text for json_each.
constexpr const char* filter_sql =
    "c.aircraft_id = ?1 "
    "AND (?2 IS NULL OR abs(d.de_deg - ?2) < 1e-9) "
    "AND (?3 IS NULL OR abs(d.da_deg - ?3) < 1e-9) "
    "AND (?4 IS NULL OR abs(d.dr_deg - ?4) < 1e-9) "
    "AND (?5 IS NULL OR c.id IN (SELECT value FROM json_each(?5)))";

void bind_filter(Statement& st, const BuildupFilter& f) {
  st.bind(1, f.aircraft_id).bind(2, f.de_deg).bind(3, f.da_deg).bind(4, f.dr_deg);
  if (f.configurations.empty()) {
    st.bind_null(5);
  } else {
    std::string ids = "[";
    for (std::size_t i = 0; i < f.configurations.size(); ++i) {
      if (i > 0) ids += ',';
      ids += std::to_string(f.configurations[i]);
    }
    st.bind(5, ids + "]");
  }
}

}  // namespace

std::vector<ControlParticipants> buildup_participants(Connection& c, const BuildupFilter& f) {
  Statement st(c, std::string("SELECT d.de_deg, d.da_deg, d.dr_deg, c.id FROM dataset d "
                              "JOIN configuration c ON c.id = d.configuration_id WHERE d.point_count > 0 AND ") +
                      filter_sql + " ORDER BY d.de_deg, d.da_deg, d.dr_deg, c.id");
  bind_filter(st, f);
  std::vector<ControlParticipants> out;
  while (st.step()) {
    const analysis::ControlSetting cs{st.get_double(0), st.get_double(1), st.get_double(2)};  // ordered by these
    if (out.empty() || out.back().controls != cs) out.push_back({cs, {}});
    out.back().configuration_ids.push_back(st.get_int64(3));
  }
  return out;
}

struct BuildupCursor::Entry {
  analysis::ControlSetting controls;
  std::array<std::int64_t, 3> key{};  // α, β, Ω̄ in matching steps
  Id configuration_id = 0;
  analysis::TestPoint point;
  std::uint32_t flags = 0;
};

BuildupCursor::BuildupCursor(std::unique_ptr<Connection> conn, const BuildupFilter& f) : conn_(std::move(conn)) {
  // SQLite sorts with a bounded cache and spills to temporary files beyond it, so
  // the walk does not grow with the number of points.
  const std::string steps = std::to_string(alpha_beta_steps_per_deg);
  const std::string omega_steps = std::to_string(omega_steps_per_unit);
  st_ = Statement(*conn_,
                  "SELECT d.de_deg, d.da_deg, d.dr_deg, "
                  "CAST(round(p.alpha_deg * " +
                      steps +
                      ") AS INTEGER) AS ka, "
                      "CAST(round(p.beta_deg * " +
                      steps +
                      ") AS INTEGER) AS kb, "
                      "CAST(round(p.omega_b_2v * " +
                      omega_steps +
                      ") AS INTEGER) AS kw, "
                      "c.id, " +
                      test_point_columns("p.") +
                      ", p.flags "
                      "FROM test_point p JOIN dataset d ON d.id = p.dataset_id "
                      "JOIN configuration c ON c.id = d.configuration_id WHERE " +
                      std::string(filter_sql) + " ORDER BY d.de_deg, d.da_deg, d.dr_deg, ka, kb, kw, c.id, p.seq");
  bind_filter(st_, f);
}

BuildupCursor::~BuildupCursor() = default;

bool BuildupCursor::read_entry(Entry& r) {
  if (!st_.step()) return false;
  Row row(st_);
  r.controls.de_deg = row.real();
  r.controls.da_deg = row.real();
  r.controls.dr_deg = row.real();
  for (auto& k : r.key) k = row.integer();
  r.configuration_id = row.integer();
  read_test_point(row, r.point);
  r.flags = static_cast<std::uint32_t>(row.integer());
  return true;
}

bool BuildupCursor::next(BuildupCondition& out) {
  if (done_) return false;
  if (!pending_) {
    pending_ = std::make_unique<Entry>();
    if (!read_entry(*pending_)) {
      done_ = true;
      return false;
    }
  }
  const auto controls = pending_->controls;
  const auto key = pending_->key;
  out.controls = controls;
  out.alpha_deg = static_cast<double>(key[0]) / alpha_beta_steps_per_deg;
  out.beta_deg = static_cast<double>(key[1]) / alpha_beta_steps_per_deg;
  out.omega_b_2v = static_cast<double>(key[2]) / omega_steps_per_unit;
  out.members.clear();
  Entry& r = *pending_;
  do {
    if (out.members.empty() || out.members.back().configuration_id != r.configuration_id) {
      out.members.push_back({r.configuration_id, {}, 0});
    }
    out.members.back().points.push_back(r.point);
    out.members.back().flags |= r.flags;
    if (!read_entry(r)) {
      done_ = true;
      return true;
    }
  } while (r.controls == controls && r.key == key);
  return true;
}

}  // namespace rotary::store

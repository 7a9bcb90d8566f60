#include "server/store/dataset_repository.hpp"

#include <limits>

namespace rotary::store {
namespace {

constexpr const char* point_select =
    "SELECT id, seq, alpha_deg, beta_deg, omega_b_2v, de_deg, da_deg, dr_deg, cx, cy, cz, c_roll, c_pitch, "
    "c_yaw, c_lift, c_drag, u_cx, u_cy, u_cz, u_c_roll, u_c_pitch, u_c_yaw, source, measured_at, flags "
    "FROM test_point ";

void read_stored_point(const Statement& st, StoredPoint& sp) {
  sp.id = st.get_int64(0);
  sp.seq = st.get_int64(1);
  read_test_point(st, 2, sp.point);
  sp.source = st.get_text(22);
  sp.measured_at = st.get_text(23);
  sp.flags = static_cast<std::uint32_t>(st.get_int64(24));
}

constexpr const char* dataset_select =
    "SELECT d.id, d.configuration_id, c.aircraft_id, c.name, d.de_deg, d.da_deg, d.dr_deg, d.source, d.label, "
    "d.created_at, d.point_count "
    "FROM dataset d JOIN configuration c ON c.id = d.configuration_id ";

DatasetRecord read_dataset(const Statement& st) {
  DatasetRecord d;
  d.id = st.get_int64(0);
  d.configuration_id = st.get_int64(1);
  d.aircraft_id = st.get_int64(2);
  d.configuration_name = st.get_text(3);
  d.controls = {st.get_double(4), st.get_double(5), st.get_double(6)};
  d.source = st.get_text(7);
  d.label = st.get_text(8);
  d.created_at = st.get_text(9);
  d.point_count = st.get_int64(10);
  return d;
}

}  // namespace

void read_test_point(const Statement& st, int first, analysis::TestPoint& p) {
  const auto col = [first](int i) { return first + i; };
  p.alpha_deg = st.get_double(col(0));
  p.beta_deg = st.get_double(col(1));
  p.omega_b_2v = st.get_double(col(2));
  p.controls = {st.get_double(col(3)), st.get_double(col(4)), st.get_double(col(5))};
  p.coefficients = {st.get_double(col(6)), st.get_double(col(7)),  st.get_double(col(8)),
                    st.get_double(col(9)), st.get_double(col(10)), st.get_double(col(11))};
  p.lift_drag = {st.get_double(col(12)), st.get_double(col(13))};
  if (st.is_null(col(14))) {
    p.uncertainty.reset();
  } else {
    std::array<double, analysis::coefficient_count> u{};
    for (int i = 0; i < 6; ++i) u[static_cast<std::size_t>(i)] = st.get_double(col(14 + i));
    p.uncertainty = u;
  }
}

Id find_or_create_dataset(Connection& c, Id configuration_id, const analysis::ControlSetting& controls,
                          const std::string& source) {
  auto& find =
      c.cached("SELECT id FROM dataset WHERE configuration_id = ? AND de_deg = ? AND da_deg = ? AND dr_deg = ?");
  find.bind(1, configuration_id).bind(2, controls.de_deg).bind(3, controls.da_deg).bind(4, controls.dr_deg);
  if (find.step()) return find.get_int64(0);
  auto& st = c.cached("INSERT INTO dataset(configuration_id, de_deg, da_deg, dr_deg, source) VALUES (?,?,?,?,?)");
  st.bind(1, configuration_id)
      .bind(2, controls.de_deg)
      .bind(3, controls.da_deg)
      .bind(4, controls.dr_deg)
      .bind(5, source)
      .run();
  return c.last_insert_rowid();
}

Id insert_import(Connection& c, Id aircraft_id, const std::string& label, std::int64_t rows,
                 std::optional<Id> token_id) {
  auto& st = c.cached("INSERT INTO import_batch(aircraft_id, label, rows, token_id) VALUES (?,?,?,?)");
  st.bind(1, aircraft_id).bind(2, label).bind(3, rows).bind(4, token_id).run();
  return c.last_insert_rowid();
}

std::vector<ImportRecord> list_imports(Connection& c, Id aircraft_id) {
  auto& st =
      c.cached("SELECT id, aircraft_id, label, rows, created_at FROM import_batch WHERE aircraft_id = ? ORDER BY id");
  st.bind(1, aircraft_id);
  std::vector<ImportRecord> out;
  while (st.step()) out.push_back({st.get_int64(0), st.get_int64(1), st.get_text(2), st.get_int64(3), st.get_text(4)});
  return out;
}

std::optional<DatasetRecord> find_dataset(Connection& c, Id id) {
  auto& st = c.cached(std::string(dataset_select) + "WHERE d.id = ?");
  st.bind(1, id);
  if (!st.step()) return std::nullopt;
  return read_dataset(st);
}

std::vector<DatasetRecord> list_datasets(Connection& c, std::optional<Id> aircraft_id) {
  auto& st = c.cached(std::string(dataset_select) + "WHERE ?1 IS NULL OR c.aircraft_id = ?1 ORDER BY d.id");
  st.bind(1, aircraft_id);
  std::vector<DatasetRecord> out;
  while (st.step()) out.push_back(read_dataset(st));
  return out;
}

std::vector<Id> insert_points(Connection& c, Id dataset_id, std::span<const NewPoint> points) {
  auto& next = c.cached("SELECT coalesce(max(seq), 0) FROM test_point WHERE dataset_id = ?");
  next.bind(1, dataset_id);
  std::int64_t seq = next.step() ? next.get_int64(0) : 0;
  next.reset();
  auto& st = c.cached(
      "INSERT INTO test_point(dataset_id, seq, alpha_deg, beta_deg, omega_b_2v, de_deg, da_deg, dr_deg, "
      "cx, cy, cz, c_roll, c_pitch, c_yaw, c_lift, c_drag, u_cx, u_cy, u_cz, u_c_roll, u_c_pitch, u_c_yaw, source, "
      "flags, import_id, run_point_id) VALUES (?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?)");
  std::vector<Id> ids;
  ids.reserve(points.size());
  for (const NewPoint& np : points) {
    const analysis::TestPoint& p = *np.point;
    const auto& k = p.coefficients;
    st.reset();
    st.bind(1, dataset_id)
        .bind(2, ++seq)
        .bind(3, p.alpha_deg)
        .bind(4, p.beta_deg)
        .bind(5, p.omega_b_2v)
        .bind(6, p.controls.de_deg)
        .bind(7, p.controls.da_deg)
        .bind(8, p.controls.dr_deg)
        .bind(9, k.cx)
        .bind(10, k.cy)
        .bind(11, k.cz)
        .bind(12, k.cl)
        .bind(13, k.cm)
        .bind(14, k.cn)
        .bind(15, p.lift_drag.c_lift)
        .bind(16, p.lift_drag.c_drag);
    for (int i = 0; i < 6; ++i) {
      if (p.uncertainty) {
        st.bind(17 + i, (*p.uncertainty)[static_cast<std::size_t>(i)]);
      } else {
        st.bind_null(17 + i);
      }
    }
    st.bind(23, np.source)
        .bind(24, static_cast<std::int64_t>(np.flags))
        .bind(25, np.import_id)
        .bind(26, np.run_point_id);
    st.run();
    ids.push_back(c.last_insert_rowid());
  }
  auto& count = c.cached("UPDATE dataset SET point_count = point_count + ? WHERE id = ?");
  count.bind(1, static_cast<std::int64_t>(points.size())).bind(2, dataset_id).run();
  return ids;
}

void update_point(Connection& c, Id test_point_id, const analysis::TestPoint& p, std::uint32_t flags) {
  auto& st = c.cached(
      "UPDATE test_point SET cx = ?, cy = ?, cz = ?, c_roll = ?, c_pitch = ?, c_yaw = ?, c_lift = ?, c_drag = ?, "
      "u_cx = ?, u_cy = ?, u_cz = ?, u_c_roll = ?, u_c_pitch = ?, u_c_yaw = ?, flags = ?, "
      "measured_at = strftime('%Y-%m-%dT%H:%M:%fZ', 'now') WHERE id = ?");
  const auto& k = p.coefficients;
  st.bind(1, k.cx).bind(2, k.cy).bind(3, k.cz).bind(4, k.cl).bind(5, k.cm).bind(6, k.cn);
  st.bind(7, p.lift_drag.c_lift).bind(8, p.lift_drag.c_drag);
  for (int i = 0; i < 6; ++i) {
    if (p.uncertainty) {
      st.bind(9 + i, (*p.uncertainty)[static_cast<std::size_t>(i)]);
    } else {
      st.bind_null(9 + i);
    }
  }
  st.bind(15, static_cast<std::int64_t>(flags)).bind(16, test_point_id).run();
  auto& rev = c.cached(
      "UPDATE dataset SET revision = revision + 1 WHERE id = (SELECT dataset_id FROM test_point WHERE id = ?)");
  rev.bind(1, test_point_id).run();
}

std::optional<DatasetVersion> dataset_version(Connection& c, Id dataset_id) {
  auto& st = c.cached("SELECT revision, point_count FROM dataset WHERE id = ?");
  st.bind(1, dataset_id);
  if (!st.step()) {
    st.reset();
    return std::nullopt;
  }
  DatasetVersion v{st.get_int64(0), st.get_int64(1)};
  st.reset();
  return v;
}

void for_each_point(Connection& c, Id dataset_id, const std::function<void(const StoredPoint&)>& fn) {
  for_each_point_after(c, dataset_id, std::numeric_limits<std::int64_t>::min(), fn);
}

void for_each_point_after(Connection& c, Id dataset_id, std::int64_t after_seq,
                          const std::function<void(const StoredPoint&)>& fn) {
  auto& st = c.cached(std::string(point_select) + "WHERE dataset_id = ? AND seq > ? ORDER BY seq");
  st.bind(1, dataset_id).bind(2, after_seq);
  StoredPoint sp;
  while (st.step()) {
    read_stored_point(st, sp);
    fn(sp);
  }
}

PointCursor::PointCursor(std::unique_ptr<Connection> conn, Id dataset_id) : conn_(std::move(conn)) {
  st_ = Statement(*conn_, std::string(point_select) + "WHERE dataset_id = ? ORDER BY seq");
  st_.bind(1, dataset_id);
}

PointCursor::~PointCursor() = default;

bool PointCursor::next(StoredPoint& out) {
  if (!st_.step()) return false;
  read_stored_point(st_, out);
  return true;
}

std::vector<StoredPoint> list_points(Connection& c, Id dataset_id) {
  std::vector<StoredPoint> out;
  for_each_point(c, dataset_id, [&](const StoredPoint& p) { out.push_back(p); });
  return out;
}

bool dataset_has_uncertainty(Connection& c, Id dataset_id) {
  auto& st = c.cached("SELECT EXISTS(SELECT 1 FROM test_point WHERE dataset_id = ? AND u_cx IS NOT NULL)");
  st.bind(1, dataset_id);
  return st.step() && st.get_int64(0) != 0;
}

std::int64_t count_points(Connection& c) {
  auto& st = c.cached("SELECT count(*) FROM test_point");
  return st.step() ? st.get_int64(0) : 0;
}

void upsert_prediction(Connection& c, Id dataset_id, Id mass_case_id, std::int64_t points_used,
                       const std::string& result_json) {
  auto& st = c.cached(
      "INSERT INTO prediction(dataset_id, mass_case_id, points_used, result_json) VALUES (?,?,?,?) "
      "ON CONFLICT(dataset_id, mass_case_id) DO UPDATE SET points_used = excluded.points_used, "
      "result_json = excluded.result_json, computed_at = strftime('%Y-%m-%dT%H:%M:%fZ', 'now')");
  st.bind(1, dataset_id).bind(2, mass_case_id).bind(3, points_used).bind(4, result_json).run();
}

std::optional<PredictionRecord> find_prediction(Connection& c, Id dataset_id, Id mass_case_id) {
  auto& st = c.cached(
      "SELECT dataset_id, mass_case_id, points_used, result_json, computed_at FROM prediction "
      "WHERE dataset_id = ? AND mass_case_id = ?");
  st.bind(1, dataset_id).bind(2, mass_case_id);
  if (!st.step()) return std::nullopt;
  return PredictionRecord{st.get_int64(0), st.get_int64(1), st.get_int64(2), st.get_text(3), st.get_text(4)};
}

}  // namespace rotary::store

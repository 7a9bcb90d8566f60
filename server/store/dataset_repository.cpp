#include "server/store/dataset_repository.hpp"

#include <limits>

#include "server/store/test_point_columns.hpp"

namespace rotary::store {
namespace {

const std::string& test_point_select() {
  static const std::string sql =
      "SELECT id, seq, " + test_point_columns() + ", source, measured_at, flags FROM test_point ";
  return sql;
}

StoredPoint& read_stored_point(const Statement& st, StoredPoint& sp) {
  Row row(st);
  sp.id = row.integer();
  sp.seq = row.integer();
  read_test_point(row, sp.point);
  sp.source = row.text();
  sp.measured_at = row.text();
  sp.flags = static_cast<std::uint32_t>(row.integer());
  return sp;
}

constexpr const char* dataset_select =
    "SELECT d.id, d.configuration_id, c.aircraft_id, c.name, d.de_deg, d.da_deg, d.dr_deg, d.source, d.label, "
    "d.created_at, d.point_count "
    "FROM dataset d JOIN configuration c ON c.id = d.configuration_id ";

DatasetRecord read_dataset(const Statement& st) {
  Row row(st);
  DatasetRecord d;
  d.id = row.integer();
  d.configuration_id = row.integer();
  d.aircraft_id = row.integer();
  d.configuration_name = row.text();
  d.controls.de_deg = row.real();
  d.controls.da_deg = row.real();
  d.controls.dr_deg = row.real();
  d.source = row.text();
  d.label = row.text();
  d.created_at = row.text();
  d.point_count = row.integer();
  return d;
}

ImportRecord read_import(const Statement& st) {
  Row row(st);
  ImportRecord r;
  r.id = row.integer();
  r.aircraft_id = row.integer();
  r.label = row.text();
  r.rows = row.integer();
  r.created_at = row.text();
  return r;
}

PredictionRecord read_prediction(const Statement& st) {
  Row row(st);
  PredictionRecord r;
  r.dataset_id = row.integer();
  r.mass_case_id = row.integer();
  r.points_used = row.integer();
  r.result_json = row.text();
  r.computed_at = row.text();
  return r;
}

}  // namespace

Id find_or_create_dataset(Connection& c, Id configuration_id, const analysis::ControlSetting& controls,
                          const std::string& source) {
  auto& find =
      c.cached("SELECT id FROM dataset WHERE configuration_id = ? AND de_deg = ? AND da_deg = ? AND dr_deg = ?")
          .bind_all(configuration_id, controls.de_deg, controls.da_deg, controls.dr_deg);
  if (find.step()) return find.get_int64(0);
  c.cached("INSERT INTO dataset(configuration_id, de_deg, da_deg, dr_deg, source) VALUES (?,?,?,?,?)")
      .bind_all(configuration_id, controls.de_deg, controls.da_deg, controls.dr_deg, source)
      .run();
  return c.last_insert_rowid();
}

Id insert_import(Connection& c, Id aircraft_id, const std::string& label, std::int64_t rows,
                 std::optional<Id> token_id) {
  c.cached("INSERT INTO import_batch(aircraft_id, label, rows, token_id) VALUES (?,?,?,?)")
      .bind_all(aircraft_id, label, rows, token_id)
      .run();
  return c.last_insert_rowid();
}

std::vector<ImportRecord> list_imports(Connection& c, Id aircraft_id) {
  return all_rows(
      c.cached("SELECT id, aircraft_id, label, rows, created_at FROM import_batch WHERE aircraft_id = ? ORDER BY id")
          .bind_all(aircraft_id),
      read_import);
}

std::optional<DatasetRecord> find_dataset(Connection& c, Id id) {
  return first_row(c.cached(std::string(dataset_select) + "WHERE d.id = ?").bind_all(id), read_dataset);
}

std::vector<DatasetRecord> list_datasets(Connection& c, std::optional<Id> aircraft_id) {
  return all_rows(c.cached(std::string(dataset_select) + "WHERE ?1 IS NULL OR c.aircraft_id = ?1 ORDER BY d.id")
                      .bind_all(aircraft_id),
                  read_dataset);
}

std::vector<Id> insert_points(Connection& c, Id dataset_id, std::span<const NewPoint> points) {
  auto& next = c.cached("SELECT coalesce(max(seq), 0) FROM test_point WHERE dataset_id = ?").bind_all(dataset_id);
  std::int64_t seq = next.step() ? next.get_int64(0) : 0;
  next.reset();
  static const std::string insert_sql = "INSERT INTO test_point(dataset_id, seq, " + test_point_columns() +
                                        ", source, flags, import_id, run_point_id) "
                                        "VALUES (?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?)";
  auto& st = c.cached(insert_sql);
  std::vector<Id> ids;
  ids.reserve(points.size());
  for (const NewPoint& np : points) {
    st.reset();
    st.bind_all(dataset_id, ++seq);
    const int next_param = bind_test_point(st, 3, *np.point);
    st.bind_all_from(next_param, np.source, static_cast<std::int64_t>(np.flags), np.import_id, np.run_point_id);
    st.run();
    ids.push_back(c.last_insert_rowid());
  }
  c.cached("UPDATE dataset SET point_count = point_count + ? WHERE id = ?")
      .bind_all(static_cast<std::int64_t>(points.size()), dataset_id)
      .run();
  return ids;
}

void update_point(Connection& c, Id test_point_id, const analysis::TestPoint& p, std::uint32_t flags) {
  static const std::string update_sql = "UPDATE test_point SET " + measured_assignments() +
                                        ", flags = ?, measured_at = strftime('%Y-%m-%dT%H:%M:%fZ', 'now') WHERE id = ?";
  auto& st = c.cached(update_sql);
  const int next_param = bind_measured(st, 1, p);
  st.bind_all_from(next_param, static_cast<std::int64_t>(flags), test_point_id).run();
  c.cached("UPDATE dataset SET revision = revision + 1 WHERE id = (SELECT dataset_id FROM test_point WHERE id = ?)")
      .bind_all(test_point_id)
      .run();
}

std::optional<DatasetVersion> dataset_version(Connection& c, Id dataset_id) {
  auto& st = c.cached("SELECT revision, point_count FROM dataset WHERE id = ?").bind_all(dataset_id);
  auto v = first_row(st, [](const Statement& s) { return DatasetVersion{s.get_int64(0), s.get_int64(1)}; });
  st.reset();  // no read snapshot left behind: the next read must see new points
  return v;
}

void for_each_point(Connection& c, Id dataset_id, const std::function<void(const StoredPoint&)>& fn) {
  for_each_point_after(c, dataset_id, std::numeric_limits<std::int64_t>::min(), fn);
}

void for_each_point_after(Connection& c, Id dataset_id, std::int64_t after_seq,
                          const std::function<void(const StoredPoint&)>& fn) {
  // Lent, not cached: `fn` may read the store on this connection while it steps.
  const auto st = c.take_cached(test_point_select() + "WHERE dataset_id = ? AND seq > ? ORDER BY seq");
  st->bind_all(dataset_id, after_seq);
  StoredPoint sp;
  while (st->step()) fn(read_stored_point(*st, sp));
}

PointCursor::PointCursor(std::unique_ptr<Connection> conn, Id dataset_id) : conn_(std::move(conn)) {
  st_ = Statement(*conn_, test_point_select() + "WHERE dataset_id = ? ORDER BY seq");
  st_.bind_all(dataset_id);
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
  auto& st = c.cached("SELECT EXISTS(SELECT 1 FROM test_point WHERE dataset_id = ? AND u_cx IS NOT NULL)")
                 .bind_all(dataset_id);
  return st.step() && st.get_int64(0) != 0;
}

std::int64_t count_points(Connection& c) {
  auto& st = c.cached("SELECT count(*) FROM test_point");
  return st.step() ? st.get_int64(0) : 0;
}

void upsert_prediction(Connection& c, Id dataset_id, Id mass_case_id, std::int64_t points_used,
                       const std::string& result_json) {
  c.cached(
       "INSERT INTO prediction(dataset_id, mass_case_id, points_used, result_json) VALUES (?,?,?,?) "
       "ON CONFLICT(dataset_id, mass_case_id) DO UPDATE SET points_used = excluded.points_used, "
       "result_json = excluded.result_json, computed_at = strftime('%Y-%m-%dT%H:%M:%fZ', 'now')")
      .bind_all(dataset_id, mass_case_id, points_used, result_json)
      .run();
}

std::optional<PredictionRecord> find_prediction(Connection& c, Id dataset_id, Id mass_case_id) {
  return first_row(c.cached("SELECT dataset_id, mass_case_id, points_used, result_json, computed_at FROM prediction "
                            "WHERE dataset_id = ? AND mass_case_id = ?")
                       .bind_all(dataset_id, mass_case_id),
                   read_prediction);
}

}  // namespace rotary::store

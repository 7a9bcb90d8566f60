#include "server/store/run_repository.hpp"

#include <bit>
#include <charconv>
#include <cstring>
#include <stdexcept>

#include "server/store/require.hpp"

namespace rotary::store {
namespace {

static_assert(std::endian::native == std::endian::little, "raw blocks are stored as the wire has them: little-endian");

// Six numbers as a JSON array in the shortest form that reads back to the same
// double. Written and read with to_chars/from_chars, which are exact: Boost.JSON 1.81
// parses some doubles one unit in the last place off, and a zero or a tare that
// comes back different would make a resumed run differ from an uninterrupted one.
std::string six_json(const Six& v) {
  std::string out = "[";
  char buf[32];
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (i > 0) out += ',';
    const auto r = std::to_chars(buf, buf + sizeof buf, v[i]);
    out.append(buf, r.ptr);
  }
  return out + "]";
}

Six six_from_json(const std::string& text) {
  Six out{};
  const char* p = text.data();
  const char* end = p + text.size();
  const auto fail = [&] { return std::runtime_error("a stored six-component vector is damaged: " + text); };
  if (p == end || *p++ != '[') throw fail();
  for (std::size_t i = 0; i < out.size(); ++i) {
    while (p != end && *p == ' ') ++p;
    const auto r = std::from_chars(p, end, out[i]);
    if (r.ec != std::errc{}) throw fail();
    p = r.ptr;
    while (p != end && *p == ' ') ++p;
    if (p == end || *p++ != (i + 1 < out.size() ? ',' : ']')) throw fail();
  }
  return out;
}

constexpr const char* run_select =
    "SELECT r.id, r.configuration_id, c.aircraft_id, r.kind, r.state, r.source, r.rig, r.de_deg, r.da_deg, r.dr_deg, "
    "r.spec_json, r.points_total, r.points_done, r.dataset_id, r.token_id, r.message, r.created_at, r.started_at, "
    "r.finished_at FROM run r JOIN configuration c ON c.id = r.configuration_id ";

template <class E>
E stored(std::optional<E> value, std::string_view column, const std::string& text) {
  if (!value) throw std::runtime_error("a stored " + std::string(column) + " is not one rotaryd knows: '" + text + "'");
  return *value;
}

RunRecord read_run(const Statement& st) {
  Row row(st);
  RunRecord r;
  r.id = row.integer();
  r.configuration_id = row.integer();
  r.aircraft_id = row.integer();
  const auto kind = row.text();
  r.kind = stored(run_kind_from_name(kind), "run kind", kind);
  const auto state = row.text();
  r.state = stored(run_state_from_name(state), "run state", state);
  const auto source = row.text();
  r.source = stored(run_source_from_name(source), "run source", source);
  r.rig = row.text();
  r.controls.de_deg = row.real();
  r.controls.da_deg = row.real();
  r.controls.dr_deg = row.real();
  r.spec_json = row.text();
  r.points_total = row.integer();
  r.points_done = row.integer();
  r.dataset_id = row.optional_integer();
  r.token_id = row.optional_integer();
  r.message = row.text();
  r.created_at = row.text();
  r.started_at = row.optional_text();
  r.finished_at = row.optional_text();
  return r;
}

constexpr const char* run_point_select =
    "SELECT id, run_id, seq, kind, alpha_deg, beta_deg, omega_b_2v, omega_rad_s, flags, slices, samples, q_pa, "
    "velocity_m_s, bridges_json, loads_json, load_uncertainty_json, test_point_id, stored_at, t_run_s FROM run_point ";

RunPointRecord read_point(const Statement& st) {
  Row row(st);
  RunPointRecord p;
  p.id = row.integer();
  p.run_id = row.integer();
  p.seq = row.integer();
  const auto kind = row.text();
  p.kind = stored(run_point_kind_from_name(kind), "run point kind", kind);
  p.alpha_deg = row.real();
  p.beta_deg = row.real();
  p.omega_b_2v = row.real();
  p.omega_rad_s = row.real();
  p.flags = static_cast<std::uint32_t>(row.integer());
  p.slices = row.integer();
  p.samples = row.integer();
  p.q_pa = row.real();
  p.velocity_m_s = row.real();
  p.bridges = six_from_json(row.text());
  p.loads = six_from_json(row.text());
  p.load_uncertainty = six_from_json(row.text());
  p.test_point_id = row.optional_integer();
  p.stored_at = row.text();
  p.t_run_s = row.optional_real();
  return p;
}

RigRecord read_rig(const Statement& st) {
  Row row(st);
  RigRecord r;
  r.id = row.text();
  r.calibration_json = row.text();
  r.saturation_mv_v = row.real();
  r.updated_at = row.text();
  r.secret_set_at = row.optional_text();
  return r;
}

constexpr const char* rig_select = "SELECT id, calibration_json, saturation_mv_v, updated_at, secret_set_at FROM rig ";

}  // namespace

Id insert_run(Connection& c, const NewRun& r) {
  c.cached(
       "INSERT INTO run(configuration_id, kind, state, source, rig, de_deg, da_deg, dr_deg, spec_json, points_total, "
       "dataset_id, token_id) VALUES (?,?,'queued',?,?,?,?,?,?,?,?,?)")
      .bind_all(r.configuration_id, name(r.kind), name(r.source), r.rig, r.controls.de_deg, r.controls.da_deg,
                r.controls.dr_deg, r.spec_json, r.points_total, r.dataset_id, r.token_id)
      .run();
  return c.last_insert_rowid();
}

std::optional<RunRecord> find_run(Connection& c, Id id) {
  return first_row(c.cached(std::string(run_select) + "WHERE r.id = ?").bind_all(id), read_run);
}

std::vector<RunRecord> list_runs(Connection& c, std::optional<RunState> state, std::int64_t limit) {
  std::optional<std::string_view> state_name;
  if (state) state_name = name(*state);
  return all_rows(c.cached(std::string(run_select) + "WHERE ?1 IS NULL OR r.state = ?1 ORDER BY r.id DESC LIMIT ?2")
                      .bind_all(state_name, limit),
                  read_run);
}

std::vector<RunRecord> queued_runs(Connection& c) {
  return all_rows(c.cached(std::string(run_select) +
                           "WHERE r.id IN (SELECT min(id) FROM run WHERE state = 'queued' GROUP BY rig) ORDER BY r.id"),
                  read_run);
}

std::optional<RunRecord> next_queued_run(Connection& c, const std::string& rig) {
  return first_row(
      c.cached(std::string(run_select) + "WHERE r.state = 'queued' AND r.rig = ? ORDER BY r.id LIMIT 1").bind_all(rig),
      read_run);
}

void set_run_state(Connection& c, Id id, RunState state, const std::string& message, bool stamp_started,
                   bool finished) {
  c.cached(
       "UPDATE run SET state = ?2, message = ?3, "
       "started_at = CASE WHEN ?4 THEN coalesce(started_at, strftime('%Y-%m-%dT%H:%M:%fZ', 'now')) ELSE started_at "
       "END, "
       "finished_at = CASE WHEN ?5 THEN strftime('%Y-%m-%dT%H:%M:%fZ', 'now') ELSE NULL END WHERE id = ?1")
      .bind_all(id, name(state), message, stamp_started ? 1 : 0, finished ? 1 : 0)
      .run();
  require(c.changes() > 0, "run", id);
}

std::vector<Id> interrupt_running_runs(Connection& c) {
  auto& sel = c.cached("SELECT id FROM run WHERE state = 'running' ORDER BY id");
  const auto ids = all_rows(sel, [](const Statement& st) { return st.get_int64(0); });
  sel.reset();
  for (Id id : ids) {
    set_run_state(c, id, RunState::interrupted, "the daemon stopped while the run was going on", false, true);
  }
  return ids;
}

Id insert_run_point(Connection& c, const RunPointRecord& p) {
  c.cached(
       "INSERT INTO run_point(run_id, seq, kind, alpha_deg, beta_deg, omega_b_2v, omega_rad_s, flags, slices, "
       "samples, q_pa, velocity_m_s, bridges_json, loads_json, load_uncertainty_json, test_point_id, t_run_s) "
       "VALUES (?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?)")
      .bind_all(p.run_id, p.seq, name(p.kind), p.alpha_deg, p.beta_deg, p.omega_b_2v, p.omega_rad_s,
                static_cast<std::int64_t>(p.flags), p.slices, p.samples, p.q_pa, p.velocity_m_s, six_json(p.bridges),
                six_json(p.loads), six_json(p.load_uncertainty), p.test_point_id, p.t_run_s)
      .run();
  const Id id = c.last_insert_rowid();
  c.cached("UPDATE run SET points_done = max(points_done, ?2) WHERE id = ?1").bind_all(p.run_id, p.seq + 1).run();
  return id;
}

void update_run_point(Connection& c, Id run_point_id, std::uint32_t flags, const Six& loads, const Six& uncertainty) {
  c.cached("UPDATE run_point SET flags = ?, loads_json = ?, load_uncertainty_json = ? WHERE id = ?")
      .bind_all(static_cast<std::int64_t>(flags), six_json(loads), six_json(uncertainty), run_point_id)
      .run();
}

void link_test_point(Connection& c, Id run_point_id, Id test_point_id) {
  c.cached("UPDATE run_point SET test_point_id = ? WHERE id = ?").bind_all(test_point_id, run_point_id).run();
}

std::optional<RunPointRecord> find_run_point(Connection& c, Id run_id, std::int64_t seq) {
  return first_row(c.cached(std::string(run_point_select) + "WHERE run_id = ? AND seq = ?").bind_all(run_id, seq),
                   read_point);
}

std::vector<RunPointRecord> list_run_points(Connection& c, Id run_id) {
  return all_rows(c.cached(std::string(run_point_select) + "WHERE run_id = ? ORDER BY seq").bind_all(run_id),
                  read_point);
}

std::vector<RunPointRecord> tare_points(Connection& c, Id configuration_id) {
  return all_rows(
      c.cached(std::string(run_point_select) +
               "WHERE kind = 'tare' AND run_id IN (SELECT id FROM run WHERE configuration_id = ? AND kind = "
               "'tare') ORDER BY run_id, seq")
          .bind_all(configuration_id),
      read_point);
}

void insert_raw_block(Connection& c, Id run_point_id, const RawBlockView& b) {
  auto& st = c.cached("INSERT INTO raw_block(run_point_id, block, t0_s, samples, data) VALUES (?,?,?,?,?)");
  st.bind(1, run_point_id)
      .bind(2, static_cast<std::int64_t>(b.block))
      .bind(3, b.t0_s)
      .bind(4, static_cast<std::int64_t>(b.samples.size() / 8))
      .bind_blob(5, b.samples.data(), b.samples.size_bytes())
      .run();
}

void insert_raw_tunnel(Connection& c, Id run_point_id, std::span<const double> records) {
  auto& st = c.cached("INSERT INTO raw_tunnel(run_point_id, records, data) VALUES (?,?,?)");
  st.bind(1, run_point_id)
      .bind(2, static_cast<std::int64_t>(records.size() / 5))
      .bind_blob(3, records.data(), records.size_bytes())
      .run();
}

bool for_each_raw_block(Connection& c, Id run_point_id, const std::function<void(const RawBlockView&)>& fn) {
  // Lent, not cached: `fn` runs between steps and may use the connection.
  const auto lent =
      c.take_cached("SELECT block, t0_s, samples, data FROM raw_block WHERE run_point_id = ? ORDER BY block");
  Statement& st = *lent;
  st.bind_all(run_point_id);
  bool any = false;
  std::vector<float> buffer;
  while (st.step()) {
    any = true;
    const auto bytes = st.get_blob(3);
    const auto samples = static_cast<std::size_t>(st.get_int64(2));
    if (bytes.size() != samples * 8 * sizeof(float)) {
      throw std::runtime_error("raw block " + std::to_string(st.get_int64(0)) + " of run point " +
                               std::to_string(run_point_id) + " is damaged: " + std::to_string(bytes.size()) +
                               " bytes for " + std::to_string(samples) + " samples");
    }
    buffer.resize(samples * 8);
    std::memcpy(buffer.data(), bytes.data(), bytes.size());
    fn({static_cast<std::uint32_t>(st.get_int64(0)), st.get_double(1), buffer});
  }
  return any;
}

std::vector<double> raw_tunnel(Connection& c, Id run_point_id) {
  auto& st = c.cached("SELECT records, data FROM raw_tunnel WHERE run_point_id = ?");
  st.bind(1, run_point_id);
  std::vector<double> out;
  if (!st.step()) return out;
  const auto bytes = st.get_blob(1);
  out.resize(bytes.size() / sizeof(double));
  std::memcpy(out.data(), bytes.data(), out.size() * sizeof(double));
  return out;
}

std::int64_t prune_raw_blocks(Connection& c, const std::string& cutoff_iso) {
  auto& st = c.cached(
      "DELETE FROM raw_block WHERE run_point_id IN (SELECT rp.id FROM run_point rp JOIN run r ON r.id = rp.run_id "
      "WHERE r.finished_at IS NOT NULL AND r.finished_at < ? AND r.state IN ('completed', 'aborted', 'failed'))");
  st.bind(1, cutoff_iso).run();
  return c.changes();
}

RigRecord get_or_create_rig(Connection& c, const std::string& id, const std::string& calibration_json,
                            double saturation_mv_v) {
  if (auto r = find_rig(c, id)) return *r;
  c.cached("INSERT INTO rig(id, calibration_json, saturation_mv_v) VALUES (?,?,?)")
      .bind_all(id, calibration_json, saturation_mv_v)
      .run();
  return *find_rig(c, id);
}

std::optional<RigRecord> find_rig(Connection& c, const std::string& id) {
  return first_row(c.cached(std::string(rig_select) + "WHERE id = ?").bind_all(id), read_rig);
}

std::vector<RigRecord> list_rigs(Connection& c) {
  return all_rows(c.cached(std::string(rig_select) + "ORDER BY id"), read_rig);
}

void set_rig_stored_key(Connection& c, const std::string& id, const std::string& stored_key_hex) {
  c.cached("UPDATE rig SET secret_stored_key = ?, secret_set_at = strftime('%Y-%m-%dT%H:%M:%fZ', 'now') WHERE id = ?")
      .bind_all(stored_key_hex, id)
      .run();
  if (c.changes() != 1) throw std::runtime_error("no rig '" + id + "' to give a secret");
}

std::optional<std::string> rig_stored_key(Connection& c, const std::string& id) {
  return first_row(
      c.cached("SELECT secret_stored_key FROM rig WHERE id = ? AND secret_stored_key IS NOT NULL").bind_all(id),
      [](const Statement& st) { return Row(st).text(); });
}

void update_rig(Connection& c, const std::string& id, const std::string& calibration_json, double saturation_mv_v) {
  c.cached(
       "UPDATE rig SET calibration_json = ?, saturation_mv_v = ?, updated_at = strftime('%Y-%m-%dT%H:%M:%fZ', 'now') "
       "WHERE id = ?")
      .bind_all(calibration_json, saturation_mv_v, id)
      .run();
}

}  // namespace rotary::store

#include "server/store/run_repository.hpp"

#include <bit>
#include <charconv>
#include <cstring>
#include <stdexcept>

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

RunRecord read_run(const Statement& st) {
  RunRecord r;
  r.id = st.get_int64(0);
  r.configuration_id = st.get_int64(1);
  r.aircraft_id = st.get_int64(2);
  r.kind = st.get_text(3);
  r.state = st.get_text(4);
  r.source = st.get_text(5);
  r.rig = st.get_text(6);
  r.controls = {st.get_double(7), st.get_double(8), st.get_double(9)};
  r.spec_json = st.get_text(10);
  r.points_total = st.get_int64(11);
  r.points_done = st.get_int64(12);
  r.dataset_id = st.get_optional_int64(13);
  r.token_id = st.get_optional_int64(14);
  r.message = st.get_text(15);
  r.created_at = st.get_text(16);
  r.started_at = st.get_optional_text(17);
  r.finished_at = st.get_optional_text(18);
  return r;
}

constexpr const char* point_select =
    "SELECT id, run_id, seq, kind, alpha_deg, beta_deg, omega_b_2v, omega_rad_s, flags, slices, samples, q_pa, "
    "velocity_m_s, bridges_json, loads_json, load_uncertainty_json, test_point_id, stored_at FROM run_point ";

RunPointRecord read_point(const Statement& st) {
  RunPointRecord p;
  p.id = st.get_int64(0);
  p.run_id = st.get_int64(1);
  p.seq = st.get_int64(2);
  p.kind = st.get_text(3);
  p.alpha_deg = st.get_double(4);
  p.beta_deg = st.get_double(5);
  p.omega_b_2v = st.get_double(6);
  p.omega_rad_s = st.get_double(7);
  p.flags = static_cast<std::uint32_t>(st.get_int64(8));
  p.slices = st.get_int64(9);
  p.samples = st.get_int64(10);
  p.q_pa = st.get_double(11);
  p.velocity_m_s = st.get_double(12);
  p.bridges = six_from_json(st.get_text(13));
  p.loads = six_from_json(st.get_text(14));
  p.load_uncertainty = six_from_json(st.get_text(15));
  p.test_point_id = st.get_optional_int64(16);
  p.stored_at = st.get_text(17);
  return p;
}

}  // namespace

Id insert_run(Connection& c, const NewRun& r) {
  auto& st = c.cached(
      "INSERT INTO run(configuration_id, kind, state, source, rig, de_deg, da_deg, dr_deg, spec_json, points_total, "
      "dataset_id, token_id) VALUES (?,?,'queued',?,?,?,?,?,?,?,?,?)");
  st.bind(1, r.configuration_id)
      .bind(2, r.kind)
      .bind(3, r.source)
      .bind(4, r.rig)
      .bind(5, r.controls.de_deg)
      .bind(6, r.controls.da_deg)
      .bind(7, r.controls.dr_deg)
      .bind(8, r.spec_json)
      .bind(9, r.points_total)
      .bind(10, r.dataset_id)
      .bind(11, r.token_id)
      .run();
  return c.last_insert_rowid();
}

std::optional<RunRecord> find_run(Connection& c, Id id) {
  auto& st = c.cached(std::string(run_select) + "WHERE r.id = ?");
  st.bind(1, id);
  if (!st.step()) return std::nullopt;
  return read_run(st);
}

std::vector<RunRecord> list_runs(Connection& c, const std::optional<std::string>& state, std::int64_t limit) {
  auto& st = c.cached(std::string(run_select) + "WHERE ?1 IS NULL OR r.state = ?1 ORDER BY r.id DESC LIMIT ?2");
  st.bind(1, state).bind(2, limit);
  std::vector<RunRecord> out;
  while (st.step()) out.push_back(read_run(st));
  return out;
}

std::vector<RunRecord> queued_runs(Connection& c) {
  auto& st = c.cached(std::string(run_select) +
                      "WHERE r.id IN (SELECT min(id) FROM run WHERE state = 'queued' GROUP BY rig) ORDER BY r.id");
  std::vector<RunRecord> out;
  while (st.step()) out.push_back(read_run(st));
  return out;
}

std::optional<RunRecord> next_queued_run(Connection& c, const std::string& rig) {
  auto& st = c.cached(std::string(run_select) + "WHERE r.state = 'queued' AND r.rig = ? ORDER BY r.id LIMIT 1");
  st.bind(1, rig);
  if (!st.step()) return std::nullopt;
  return read_run(st);
}

void set_run_state(Connection& c, Id id, const std::string& state, const std::string& message, bool stamp_started,
                   bool finished) {
  auto& st = c.cached(
      "UPDATE run SET state = ?2, message = ?3, "
      "started_at = CASE WHEN ?4 THEN coalesce(started_at, strftime('%Y-%m-%dT%H:%M:%fZ', 'now')) ELSE started_at END, "
      "finished_at = CASE WHEN ?5 THEN strftime('%Y-%m-%dT%H:%M:%fZ', 'now') ELSE NULL END WHERE id = ?1");
  st.bind(1, id).bind(2, state).bind(3, message).bind(4, stamp_started ? 1 : 0).bind(5, finished ? 1 : 0).run();
  if (c.changes() == 0) throw std::runtime_error("run " + std::to_string(id) + " does not exist");
}

std::vector<Id> interrupt_running_runs(Connection& c) {
  std::vector<Id> ids;
  auto& sel = c.cached("SELECT id FROM run WHERE state = 'running' ORDER BY id");
  while (sel.step()) ids.push_back(sel.get_int64(0));
  sel.reset();
  for (Id id : ids) set_run_state(c, id, "interrupted", "the daemon stopped while the run was going on", false, true);
  return ids;
}

Id insert_run_point(Connection& c, const RunPointRecord& p) {
  auto& st = c.cached(
      "INSERT INTO run_point(run_id, seq, kind, alpha_deg, beta_deg, omega_b_2v, omega_rad_s, flags, slices, samples, "
      "q_pa, velocity_m_s, bridges_json, loads_json, load_uncertainty_json, test_point_id) "
      "VALUES (?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?)");
  st.bind(1, p.run_id)
      .bind(2, p.seq)
      .bind(3, p.kind)
      .bind(4, p.alpha_deg)
      .bind(5, p.beta_deg)
      .bind(6, p.omega_b_2v)
      .bind(7, p.omega_rad_s)
      .bind(8, static_cast<std::int64_t>(p.flags))
      .bind(9, p.slices)
      .bind(10, p.samples)
      .bind(11, p.q_pa)
      .bind(12, p.velocity_m_s)
      .bind(13, six_json(p.bridges))
      .bind(14, six_json(p.loads))
      .bind(15, six_json(p.load_uncertainty))
      .bind(16, p.test_point_id)
      .run();
  const Id id = c.last_insert_rowid();
  auto& done = c.cached("UPDATE run SET points_done = max(points_done, ?2) WHERE id = ?1");
  done.bind(1, p.run_id).bind(2, p.seq + 1).run();
  return id;
}

void update_run_point(Connection& c, Id run_point_id, std::uint32_t flags, const Six& loads, const Six& uncertainty) {
  auto& st = c.cached("UPDATE run_point SET flags = ?, loads_json = ?, load_uncertainty_json = ? WHERE id = ?");
  st.bind(1, static_cast<std::int64_t>(flags)).bind(2, six_json(loads)).bind(3, six_json(uncertainty));
  st.bind(4, run_point_id).run();
}

void link_test_point(Connection& c, Id run_point_id, Id test_point_id) {
  auto& st = c.cached("UPDATE run_point SET test_point_id = ? WHERE id = ?");
  st.bind(1, test_point_id).bind(2, run_point_id).run();
}

std::optional<RunPointRecord> find_run_point(Connection& c, Id run_id, std::int64_t seq) {
  auto& st = c.cached(std::string(point_select) + "WHERE run_id = ? AND seq = ?");
  st.bind(1, run_id).bind(2, seq);
  if (!st.step()) return std::nullopt;
  return read_point(st);
}

std::vector<RunPointRecord> list_run_points(Connection& c, Id run_id) {
  auto& st = c.cached(std::string(point_select) + "WHERE run_id = ? ORDER BY seq");
  st.bind(1, run_id);
  std::vector<RunPointRecord> out;
  while (st.step()) out.push_back(read_point(st));
  return out;
}

std::vector<RunPointRecord> tare_points(Connection& c, Id configuration_id) {
  auto& st = c.cached(std::string(point_select) +
                      "WHERE kind = 'tare' AND run_id IN (SELECT id FROM run WHERE configuration_id = ? AND kind = "
                      "'tare') ORDER BY run_id, seq");
  st.bind(1, configuration_id);
  std::vector<RunPointRecord> out;
  while (st.step()) out.push_back(read_point(st));
  return out;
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
  auto& st = c.cached("SELECT block, t0_s, samples, data FROM raw_block WHERE run_point_id = ? ORDER BY block");
  st.bind(1, run_point_id);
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
  auto& st = c.cached("INSERT INTO rig(id, calibration_json, saturation_mv_v) VALUES (?,?,?)");
  st.bind(1, id).bind(2, calibration_json).bind(3, saturation_mv_v).run();
  return *find_rig(c, id);
}

std::optional<RigRecord> find_rig(Connection& c, const std::string& id) {
  auto& st = c.cached("SELECT id, calibration_json, saturation_mv_v, updated_at FROM rig WHERE id = ?");
  st.bind(1, id);
  if (!st.step()) return std::nullopt;
  return RigRecord{st.get_text(0), st.get_text(1), st.get_double(2), st.get_text(3)};
}

std::vector<RigRecord> list_rigs(Connection& c) {
  auto& st = c.cached("SELECT id, calibration_json, saturation_mv_v, updated_at FROM rig ORDER BY id");
  std::vector<RigRecord> out;
  while (st.step()) out.push_back({st.get_text(0), st.get_text(1), st.get_double(2), st.get_text(3)});
  return out;
}

void update_rig(Connection& c, const std::string& id, const std::string& calibration_json, double saturation_mv_v) {
  auto& st = c.cached(
      "UPDATE rig SET calibration_json = ?, saturation_mv_v = ?, updated_at = strftime('%Y-%m-%dT%H:%M:%fZ', 'now') "
      "WHERE id = ?");
  st.bind(1, calibration_json).bind(2, saturation_mv_v).bind(3, id).run();
}

}  // namespace rotary::store

#pragma once
// Datasets (one configuration at one control setting) and their test points.
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "server/store/records.hpp"
#include "server/store/sqlite.hpp"

namespace rotary::store {

// The dataset of a configuration at a control setting, created on first use.
Id find_or_create_dataset(Connection& c, Id configuration_id, const analysis::ControlSetting& controls,
                          const std::string& source);
std::optional<DatasetRecord> find_dataset(Connection& c, Id id);
// All datasets, or those of one aircraft.
std::vector<DatasetRecord> list_datasets(Connection& c, std::optional<Id> aircraft_id);

struct NewPoint {
  const analysis::TestPoint* point = nullptr;
  std::string source;  // e.g. "import 3, line 12" or "run 5, point 7"
  std::optional<Id> import_id;
  std::optional<Id> run_point_id;
  std::uint32_t flags = 0;
};

// Appends points after the dataset's last sequence number; returns their ids.
std::vector<Id> insert_points(Connection& c, Id dataset_id, std::span<const NewPoint> points);
// Replaces the coefficients of a stored point (a run point reduced again).
void update_point(Connection& c, Id test_point_id, const analysis::TestPoint& p, std::uint32_t flags);

struct ImportRecord {
  Id id = 0;
  Id aircraft_id = 0;
  std::string label;
  std::int64_t rows = 0;
  std::string created_at;
};
Id insert_import(Connection& c, Id aircraft_id, const std::string& label, std::int64_t rows,
                 std::optional<Id> token_id);
std::vector<ImportRecord> list_imports(Connection& c, Id aircraft_id);

// Visits the points of a dataset in sequence order without holding them all.
void for_each_point(Connection& c, Id dataset_id, const std::function<void(const StoredPoint&)>& fn);
// Only those after sequence number `after_seq`: the points added since a reader last looked.
void for_each_point_after(Connection& c, Id dataset_id, std::int64_t after_seq,
                          const std::function<void(const StoredPoint&)>& fn);

// What tells a reader holding a dataset's points whether they are still its points:
// the revision goes up when a stored point changes, the count when points are added.
struct DatasetVersion {
  std::int64_t revision = 0;
  std::int64_t point_count = 0;
};
std::optional<DatasetVersion> dataset_version(Connection& c, Id dataset_id);
std::vector<StoredPoint> list_points(Connection& c, Id dataset_id);

// The points of a dataset one at a time, in sequence order, from a connection of the
// cursor's own (an export streamed while the client takes it): memory stays that of
// one point, and a read transaction begun on the connection keeps one snapshot.
class PointCursor {
 public:
  PointCursor(std::unique_ptr<Connection> conn, Id dataset_id);
  PointCursor(const PointCursor&) = delete;
  PointCursor& operator=(const PointCursor&) = delete;
  ~PointCursor();
  bool next(StoredPoint& out);

 private:
  std::unique_ptr<Connection> conn_;
  Statement st_;
};
bool dataset_has_uncertainty(Connection& c, Id dataset_id);

std::int64_t count_points(Connection& c);

struct PredictionRecord {
  Id dataset_id = 0;
  Id mass_case_id = 0;
  std::int64_t points_used = 0;
  std::string result_json;
  std::string computed_at;
};
void upsert_prediction(Connection& c, Id dataset_id, Id mass_case_id, std::int64_t points_used,
                       const std::string& result_json);
std::optional<PredictionRecord> find_prediction(Connection& c, Id dataset_id, Id mass_case_id);

}  // namespace rotary::store

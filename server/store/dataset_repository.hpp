#pragma once
// Datasets (one configuration at one control setting) and their test points.
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "server/store/records.hpp"
#include "server/store/sqlite.hpp"

namespace rotary::store {

Id insert_dataset(Connection& c, Id configuration_id, const analysis::ControlSetting& controls,
                  const std::string& source, const std::string& label);
std::optional<DatasetRecord> find_dataset(Connection& c, Id id);
// All datasets, or those of one aircraft.
std::vector<DatasetRecord> list_datasets(Connection& c, std::optional<Id> aircraft_id);

struct NewPoint {
  const analysis::TestPoint* point = nullptr;
  std::string source;  // e.g. "import:12" (line 12 of the imported table)
};

// Appends points after the dataset's last sequence number; returns how many.
std::size_t insert_points(Connection& c, Id dataset_id, std::span<const NewPoint> points);

// Visits the points of a dataset in sequence order without holding them all.
void for_each_point(Connection& c, Id dataset_id, const std::function<void(const StoredPoint&)>& fn);
std::vector<StoredPoint> list_points(Connection& c, Id dataset_id);
bool dataset_has_uncertainty(Connection& c, Id dataset_id);

std::int64_t count_points(Connection& c);

}  // namespace rotary::store

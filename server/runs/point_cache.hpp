#pragma once
// The points of the datasets being predicted, kept between computations, so that a
// new point costs reading that point and not the whole dataset again (4347 rows of
// the GTM table are milliseconds; the prediction itself a tenth of one).
#include <cstdint>
#include <map>
#include <vector>

#include "analysis/aircraft/aircraft.hpp"
#include "server/store/records.hpp"

namespace rotary::store {
class Connection;
}

namespace rotary::runs {

class DatasetPointCache {
 public:
  explicit DatasetPointCache(std::size_t max_datasets = 16) : max_datasets_(max_datasets) {}

  // The dataset's points as stored, or null when there is no such dataset. Valid
  // until the next call. Not thread-safe: one owner calls it.
  const std::vector<analysis::TestPoint>* points(store::Connection& c, store::Id dataset_id);

  [[nodiscard]] std::uint64_t full_reads() const { return full_reads_; }

 private:
  struct Entry {
    std::int64_t revision = 0;
    std::int64_t last_seq = 0;
    std::vector<analysis::TestPoint> points;
    std::uint64_t last_used = 0;
  };
  void read_all(store::Connection& c, store::Id dataset_id, Entry& e);
  void evict_if_full();

  std::size_t max_datasets_;
  std::map<store::Id, Entry> entries_;
  std::uint64_t clock_ = 0;
  std::uint64_t full_reads_ = 0;
};

}  // namespace rotary::runs

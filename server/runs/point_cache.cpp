#include "server/runs/point_cache.hpp"

#include <algorithm>

#include "server/store/dataset_repository.hpp"

namespace rotary::runs {

// The version is read before the points: a change committed in between is read with
// them but leaves the older revision cached, so the next call (which the change's own
// notification brings) reads everything again. Stale points are never kept.
const std::vector<analysis::TestPoint>* DatasetPointCache::points(store::Connection& c, store::Id dataset_id) {
  const auto version = store::dataset_version(c, dataset_id);
  if (!version) {
    entries_.erase(dataset_id);
    return nullptr;
  }
  auto it = entries_.find(dataset_id);
  const bool appended_only = it != entries_.end() && it->second.revision == version->revision &&
                             static_cast<std::int64_t>(it->second.points.size()) <= version->point_count;
  if (!appended_only) {
    if (it == entries_.end()) {
      evict_if_full();
      it = entries_.emplace(dataset_id, Entry{}).first;
    }
    it->second.revision = version->revision;
    read_all(c, dataset_id, it->second);
  } else {
    auto& e = it->second;
    store::for_each_point_after(c, dataset_id, e.last_seq, [&](const store::StoredPoint& p) {
      e.points.push_back(p.point);
      e.last_seq = p.seq;
    });
  }
  it->second.last_used = ++clock_;
  return &it->second.points;
}

void DatasetPointCache::read_all(store::Connection& c, store::Id dataset_id, Entry& e) {
  ++full_reads_;
  e.points.clear();
  e.last_seq = 0;
  store::for_each_point(c, dataset_id, [&](const store::StoredPoint& p) {
    e.points.push_back(p.point);
    e.last_seq = p.seq;
  });
}

void DatasetPointCache::evict_if_full() {
  if (entries_.size() < max_datasets_) return;
  const auto oldest = std::min_element(entries_.begin(), entries_.end(), [](const auto& a, const auto& b) {
    return a.second.last_used < b.second.last_used;
  });
  entries_.erase(oldest);
}

}  // namespace rotary::runs

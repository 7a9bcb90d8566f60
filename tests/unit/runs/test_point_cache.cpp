// The live predictor's point cache: it reads only what was added, and everything
// again when a stored point was changed in place.
#include <gtest/gtest.h>

#include "server/runs/point_cache.hpp"
#include "server/store/aircraft_repository.hpp"
#include "server/store/dataset_repository.hpp"
#include "server/store/store.hpp"

using namespace rotary;

namespace {

class PointCache : public ::testing::Test {
 protected:
  PointCache() : store_({":memory:"}) {
    dataset_ = store_.write([](store::Connection& c) {
      const auto aircraft = store::insert_aircraft(c, "A", {2.0, 0.5, 0.25, 0.25});
      const auto config = store::insert_configuration(c, aircraft, "BWHV", {"B", "W", "H", "V"}, std::nullopt);
      return store::find_or_create_dataset(c, config, {}, "run");
    });
  }

  std::vector<store::Id> add(double alpha, int n) {
    return store_.write([&](store::Connection& c) {
      std::vector<analysis::TestPoint> pts(static_cast<std::size_t>(n));
      std::vector<store::NewPoint> np;
      for (int i = 0; i < n; ++i) {
        pts[static_cast<std::size_t>(i)].alpha_deg = alpha + i;
        pts[static_cast<std::size_t>(i)].coefficients.cm = -0.01 * (alpha + i);
      }
      for (const auto& p : pts) np.push_back({&p, "test", std::nullopt, std::nullopt, 0});
      return store::insert_points(c, dataset_, np);
    });
  }

  std::vector<analysis::TestPoint> read(runs::DatasetPointCache& cache) {
    return store_.read([&](store::Connection& c) {
      const auto* p = cache.points(c, dataset_);
      return p ? *p : std::vector<analysis::TestPoint>{};
    });
  }

  store::Store store_;
  store::Id dataset_ = 0;
};

}  // namespace

TEST_F(PointCache, NewPointsAreReadAloneAndInOrder) {
  runs::DatasetPointCache cache;
  add(0.0, 3);
  EXPECT_EQ(read(cache).size(), 3u);
  add(10.0, 2);
  const auto pts = read(cache);
  ASSERT_EQ(pts.size(), 5u);
  EXPECT_EQ(pts[3].alpha_deg, 10.0);
  EXPECT_EQ(pts[4].alpha_deg, 11.0);
  EXPECT_EQ(cache.full_reads(), 1u);  // the second call read two rows, not five
  EXPECT_EQ(read(cache).size(), 5u);
  EXPECT_EQ(cache.full_reads(), 1u);
}

TEST_F(PointCache, APointChangedInPlaceIsReadAgain) {
  runs::DatasetPointCache cache;
  const auto ids = add(0.0, 3);
  ASSERT_EQ(read(cache).at(1).coefficients.cm, -0.01);
  analysis::TestPoint changed;
  changed.alpha_deg = 1.0;
  changed.coefficients.cm = 0.5;
  store_.write([&](store::Connection& c) { store::update_point(c, ids[1], changed, 0); });
  const auto pts = read(cache);
  ASSERT_EQ(pts.size(), 3u);
  EXPECT_EQ(pts[1].coefficients.cm, 0.5);
  EXPECT_EQ(cache.full_reads(), 2u);
}

TEST_F(PointCache, ADatasetThatIsGoneGivesNothing) {
  runs::DatasetPointCache cache;
  add(0.0, 1);
  EXPECT_EQ(read(cache).size(), 1u);
  store_.write([&](store::Connection& c) { c.exec("DELETE FROM dataset WHERE id = " + std::to_string(dataset_)); });
  EXPECT_TRUE(read(cache).empty());
}

TEST_F(PointCache, TheLeastRecentlyUsedDatasetMakesRoom) {
  runs::DatasetPointCache cache(1);
  add(0.0, 2);
  EXPECT_EQ(read(cache).size(), 2u);
  const auto other = store_.write([](store::Connection& c) {
    const auto config = store::find_configuration_by_name(c, 1, "BWHV")->id;
    return store::find_or_create_dataset(c, config, {-20.0, 0.0, -30.0}, "run");
  });
  store_.read([&](store::Connection& c) { EXPECT_TRUE(cache.points(c, other)->empty()); });
  EXPECT_EQ(read(cache).size(), 2u);
  EXPECT_EQ(cache.full_reads(), 3u);  // the first dataset was evicted and read whole again
}

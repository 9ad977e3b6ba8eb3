#include <gtest/gtest.h>

#include <string>

#include "leash/mapping/map_params.h"
#include "leash/mapping/occupancy_map.h"
#include "leash/mapping/person_boxes.h"

namespace leash::mapping {
namespace {

template <class P>
std::string errorOf(const P& p) {
  try {
    p.validate();
  } catch (const ParamError& e) {
    return e.what();
  }
  return "";
}

TEST(MapParams, DefaultsAreValidAndFollowTheReference) {
  const MapParams p;
  EXPECT_EQ(errorOf(p), "");
  EXPECT_DOUBLE_EQ(p.resolution_m, 0.1);
  EXPECT_DOUBLE_EQ(p.log_odds_min, -2.0);
  EXPECT_DOUBLE_EQ(p.log_odds_max, 4.0);
  EXPECT_EQ(p.query_max_height, 6);
  EXPECT_DOUBLE_EQ(p.ground_clearance_m, 0.10);
  EXPECT_DOUBLE_EQ(p.flat_query_radius_m, 3.0);
  // R(h) = 3^(h/3) - 0.25: 0.75, 1.19, 1.83, 2.75, 4.08, 5.99, 8.75 m.
  const OccupancyMap map(p);
  const double expected[] = {0.75, 1.19, 1.83, 2.75, 4.08, 5.99, 8.75};
  for (int h = 0; h <= 6; ++h) EXPECT_NEAR(map.radiusForHeight(h), expected[h], 0.005) << h;
  EXPECT_DOUBLE_EQ(map.cellSize(3), 0.8);
  EXPECT_EQ(errorOf(PersonBoxParams{}), "");
}

TEST(MapParams, BadValuesNameTheFieldAndWhatWasExpected) {
  MapParams p;
  p.resolution_m = 0.0;
  EXPECT_EQ(errorOf(p), "resolution_m: expected a number in [0.01, 2], got 0");
  p = MapParams{};
  p.block_height = 7;
  EXPECT_EQ(errorOf(p), "block_height: expected an integer in [1, 6], got 7");
  p = MapParams{};
  p.log_odds_miss = 0.0;
  EXPECT_EQ(errorOf(p), "log_odds_miss: expected a number in [-31, 0), got 0");
  p = MapParams{};
  p.log_odds_hit = 40.0;
  EXPECT_EQ(errorOf(p), "log_odds_hit: expected a number in (0, 31], got 40");
  p = MapParams{};
  p.coarsen_base = 1.0;
  EXPECT_EQ(errorOf(p), "coarsen_base: expected a number in (1, 100], got 1");
  p = MapParams{};
  p.query_radius_m = -1.0;
  EXPECT_EQ(errorOf(p), "query_radius_m: expected a number in (0, 1000], got -1");
  p = MapParams{};
  p.occupied_threshold_log_odds = 4.0;
  EXPECT_EQ(errorOf(p),
            "occupied_threshold_log_odds: expected a number between log_odds_min (-2) and log_odds_max (4), got 4");
  p = MapParams{};
  p.log_odds_min = -1.0;
  p.occupied_threshold_log_odds = -1.5;
  EXPECT_EQ(errorOf(p),
            "occupied_threshold_log_odds: expected a number between log_odds_min (-1) and log_odds_max (4), got -1.5");
}

TEST(MapParams, TheMapRejectsBadParams) {
  MapParams p;
  p.surface_margin_m = -0.1;
  try {
    OccupancyMap map(p);
    FAIL() << "no throw";
  } catch (const ParamError& e) {
    EXPECT_STREQ(e.what(), "surface_margin_m: expected a number in [0, 10], got -0.1");
  }
}

TEST(PersonBoxParams, BadValuesNameTheFieldAndWhatWasExpected) {
  PersonBoxParams p;
  p.center_fraction = 0.0;
  EXPECT_EQ(errorOf(p), "center_fraction: expected a number in (0, 1], got 0");
  p = PersonBoxParams{};
  p.min_valid_pixels = 0;
  EXPECT_EQ(errorOf(p), "min_valid_pixels: expected an integer in [1, 10000], got 0");
  p = PersonBoxParams{};
  p.padding_m = 11;
  EXPECT_EQ(errorOf(p), "padding_m: expected a number in [0, 10], got 11");
}

}  // namespace
}  // namespace leash::mapping

// People in a planar laser scan: synthetic scans ray-cast against legs (circles) and walls (segments)
// at a leg-height scanner's resolution (planar_scan.h: 512 beams over 180 deg, as the real ROS1 bag).
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "leash/core/angles.h"
#include "leash/core/error.h"
#include "leash/perception/planar_people.h"
#include "../tracking/planar_scan.h"

namespace leash::perception {
namespace {

using test::Circle;
using test::legsAt;
using test::planarScan;
using test::Segment;

TEST(PlanarPeople, TwoLegsAreOnePerson) {
  const LidarScan scan = planarScan(legsAt({2.5, 0.5}), {});
  const auto people = extractPlanarPeople(scan, PlanarPeopleParams{});
  ASSERT_EQ(people.size(), 1u);
  EXPECT_EQ(people[0].legs, 2);
  // The legs' centroids lie on their front arcs, r pi / 4 = 4.7 cm nearer than the axes.
  EXPECT_NEAR((people[0].centre_L - Eigen::Vector2d(2.5, 0.5)).norm(), 0.047, 0.01);
  EXPECT_NEAR(people[0].range_m, people[0].centre_L.norm(), 1e-12);
  EXPECT_GT(people[0].width_m, 0.3);
  EXPECT_LT(people[0].width_m, 0.45);
  EXPECT_GE(people[0].points.size(), 10u);
  for (int i : people[0].points) EXPECT_TRUE(scan.points[static_cast<std::size_t>(i)].valid);
}

TEST(PlanarPeople, UnpairedLegsAreTwoPeopleOrNone) {
  PlanarPeopleParams p;
  p.pair_legs = false;
  const LidarScan scan = planarScan(legsAt({2.5, 0.5}), {});
  const auto people = extractPlanarPeople(scan, p);
  ASSERT_EQ(people.size(), 2u);
  EXPECT_EQ(people[0].legs, 1);
  EXPECT_EQ(people[1].legs, 1);
  // Legs farther apart than max_leg_pair_distance_m stay single: people, or dropped.
  const LidarScan wide = planarScan(legsAt({2.5, 0.5}, 0.9), {});
  EXPECT_EQ(extractPlanarPeople(wide, PlanarPeopleParams{}).size(), 2u);
  PlanarPeopleParams drop;
  drop.single_legs_are_people = false;
  EXPECT_TRUE(extractPlanarPeople(wide, drop).empty());
  EXPECT_EQ(extractPlanarPeople(scan, drop).size(), 1u);
}

TEST(PlanarPeople, AWallIsNoPersonAndPeopleInFrontOfItAreFound) {
  const Segment wall{{3.0, -2.0}, {3.0, 2.0}};
  EXPECT_TRUE(extractPlanarPeople(planarScan({}, {wall}), PlanarPeopleParams{}).empty());
  // A wall piece longer than a person is too wide; a shorter one is too straight.
  EXPECT_TRUE(extractPlanarPeople(planarScan({}, {Segment{{2.0, 0.0}, {2.0, 0.9}}}), PlanarPeopleParams{}).empty());
  EXPECT_TRUE(extractPlanarPeople(planarScan({}, {Segment{{2.0, 0.0}, {2.0, 0.5}}}), PlanarPeopleParams{}).empty());
  PlanarPeopleParams no_thickness;
  no_thickness.min_person_thickness_m = 0.0;
  EXPECT_EQ(extractPlanarPeople(planarScan({}, {Segment{{2.0, 0.0}, {2.0, 0.5}}}), no_thickness).size(), 1u);
  std::vector<Circle> legs = legsAt({1.5, -0.6});
  for (const Circle& c : legsAt({2.0, 0.8})) legs.push_back(c);
  const auto people = extractPlanarPeople(planarScan(legs, {wall}), PlanarPeopleParams{});
  ASSERT_EQ(people.size(), 2u);
  EXPECT_LT(people[0].range_m, people[1].range_m);  // nearest first
  EXPECT_NEAR(people[0].centre_L.x(), 1.5, 0.1);
  EXPECT_NEAR(people[0].centre_L.y(), -0.6, 0.1);
  EXPECT_NEAR(people[1].centre_L.x(), 2.0, 0.1);
  EXPECT_NEAR(people[1].centre_L.y(), 0.8, 0.1);
}

TEST(PlanarPeople, AWideClusterIsOnePersonAndAThinPoleIsNone) {
  // A body at torso height (0.2 m radius: 0.4 m across, wider than a leg).
  const auto body = extractPlanarPeople(planarScan({Circle{{2.0, 0.0}, 0.2}}, {}), PlanarPeopleParams{});
  ASSERT_EQ(body.size(), 1u);
  EXPECT_EQ(body[0].legs, 0);
  EXPECT_NEAR(body[0].centre_L.x(), 2.0 - 0.2 * kPi / 4, 0.02);
  EXPECT_GT(body[0].thickness_m, 0.03);
  // A 1 cm pole spans less than min_leg_width_m.
  EXPECT_TRUE(extractPlanarPeople(planarScan({Circle{{1.0, 0.0}, 0.01}}, {}), PlanarPeopleParams{}).empty());
}

TEST(PlanarPeople, RangeGate) {
  const LidarScan scan = planarScan(legsAt({2.5, 0.0}), {});
  PlanarPeopleParams p;
  p.max_range_m = 2.0;
  EXPECT_TRUE(extractPlanarPeople(scan, p).empty());
  p.max_range_m = 8.0;
  p.min_range_m = 3.0;
  EXPECT_TRUE(extractPlanarPeople(scan, p).empty());
}

TEST(PlanarPeople, NonFiniteAndInvalidReturnsAreSkipped) {
  const LidarScan clean = planarScan(legsAt({2.5, 0.5}), {});
  const auto expected = extractPlanarPeople(clean, PlanarPeopleParams{});
  ASSERT_EQ(expected.size(), 1u);
  LidarScan dirty = clean;
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  // Invalid beams that claim a position beside the legs, and "valid" beams with non-finite coordinates.
  for (int i = 0; i < 512; i += 7) {
    LidarPoint& q = dirty.points[static_cast<std::size_t>(i)];
    if (q.valid) continue;
    if (i % 3 == 0) {
      q.x = nan;
      q.valid = true;
    } else if (i % 3 == 1) {
      q.x = 2.5f;
      q.y = inf;
      q.valid = true;
    } else {
      q.x = 2.45f;  // right at the legs, but not a return
      q.y = 0.5f;
      q.valid = false;
    }
  }
  const auto people = extractPlanarPeople(dirty, PlanarPeopleParams{});
  ASSERT_EQ(people.size(), 1u);
  EXPECT_EQ(people[0].points, expected[0].points);
  EXPECT_EQ(people[0].centre_L, expected[0].centre_L);
  // An empty scan, and one with nothing valid, give nobody.
  EXPECT_TRUE(extractPlanarPeople(LidarScan{}, PlanarPeopleParams{}).empty());
  LidarScan none = clean;
  for (LidarPoint& q : none.points) q.valid = false;
  EXPECT_TRUE(extractPlanarPeople(none, PlanarPeopleParams{}).empty());
}

std::string paramError(const PlanarPeopleParams& p) {
  try {
    p.validate();
  } catch (const ParamError& e) {
    return e.field() + ": " + e.message();
  }
  return "";
}

TEST(PlanarPeople, ParamsAreChecked) {
  PlanarPeopleParams p;
  EXPECT_EQ(paramError(p), "");
  p.max_range_m = 0.05;
  EXPECT_EQ(paramError(p), "max_range_m: expected a number > min_range_m = 0.1, got 0.05");
  p = PlanarPeopleParams{};
  p.max_cluster_points = 2;
  EXPECT_EQ(paramError(p), "max_cluster_points: expected a number >= min_cluster_points = 3, got 2");
  p = PlanarPeopleParams{};
  p.max_leg_width_m = 0.01;
  EXPECT_EQ(paramError(p), "max_leg_width_m: expected a number >= min_leg_width_m = 0.04, got 0.01");
  p = PlanarPeopleParams{};
  p.max_person_width_m = 0.2;
  EXPECT_EQ(paramError(p), "max_person_width_m: expected a number >= max_leg_width_m = 0.25, got 0.2");
  p = PlanarPeopleParams{};
  p.cluster_tolerance_m = 0.0;
  EXPECT_THROW(extractPlanarPeople(LidarScan{}, p), ParamError);
}

}  // namespace
}  // namespace leash::perception

// The OMPL baseline planner: it plans around a box and a person, its controller drives a kinematic
// base to the goal without touching anything, equal seeds give equal paths, an unreachable goal or a
// blocked start stops the base, and bad params name the field.
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "leash/baselines/navigation/ompl_planner.h"
#include "leash/core/error.h"

namespace leash::baselines::navigation {
namespace {

using leash::navigation::FixedObstacleSource;
using leash::navigation::FollowGoal;
using leash::navigation::NoPeopleSource;
using leash::navigation::Obstacle;
using leash::navigation::PersonBox;

SensorSuite anymal() {
  SensorSuite suite;
  suite.footprint = {0.93, 0.53, 0.7};
  suite.limits = {1.0, 0.5, 1.0, 1.0, 2.0};
  return suite;
}

/// 0.1 m cells filling the box [x0, x1] x [y0, y1], 0.1-0.6 m above the ground.
std::vector<Obstacle> wall(double x0, double x1, double y0, double y1) {
  std::vector<Obstacle> cells;
  for (double x = x0 + 0.05; x < x1; x += 0.1)
    for (double y = y0 + 0.05; y < y1; y += 0.1)
      for (double z = 0.15; z < 0.6; z += 0.1) cells.push_back({Eigen::Vector3d(x, y, z), 0.1});
  return cells;
}

/// One person standing still at a fixed place, seen at every call.
class StandingPerson final : public leash::navigation::PeopleSource {
 public:
  explicit StandingPerson(Eigen::Vector2d p) : p_(std::move(p)) {}
  void boxes(const leash::navigation::PlannerInput& in, std::vector<PersonBox>& out) override {
    out.push_back({Eigen::Vector3d(p_.x(), p_.y(), 0.875), Eigen::Vector3d(0.25, 0.25, 0.875), in.t_ns});
  }

 private:
  Eigen::Vector2d p_;
};

FollowGoal goalAt(double x, double y, double yaw = 0.0) {
  FollowGoal g;
  g.valid = true;
  g.p_OG = {x, y};
  g.yaw_OG = yaw;
  return g;
}

VelocityCommand planOnce(OmplPlanner& planner, const Pose2& X_OR, const FollowGoal& goal, TimeNs t_ns = 0) {
  const tracking::LeaderEstimate leader;
  const SensorFrame none;
  return planner.plan({t_ns, X_OR, VelocityCommand{}, goal, leader, none});
}

std::unique_ptr<OmplPlanner> plannerWith(std::vector<Obstacle> cells, std::uint64_t seed = 1,
                                         OmplPlannerParams p = OmplPlannerParams{},
                                         std::unique_ptr<leash::navigation::PeopleSource> people = nullptr) {
  p.time_budget_s = 10.0;  // only the iteration budget ends a replan: deterministic
  if (!people) people = std::make_unique<NoPeopleSource>();
  return std::make_unique<OmplPlanner>(p, anymal(), std::make_unique<FixedObstacleSource>(std::move(cells)),
                                       std::move(people), seed);
}

/// Every state of the path, and states every 2 cm between them, are free with the margins.
void expectPathFree(const OmplPlanner& planner) {
  const std::vector<Pose2>& path = planner.path();
  ASSERT_GE(path.size(), 2u);
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const double len = std::hypot(path[i + 1].x - path[i].x, path[i + 1].y - path[i].y);
    const int n = std::max(1, static_cast<int>(std::ceil(len / 0.02)));
    for (int k = 0; k <= n; ++k) {
      const double s = static_cast<double>(k) / n;
      const Pose2 X{path[i].x + s * (path[i + 1].x - path[i].x), path[i].y + s * (path[i + 1].y - path[i].y),
                    path[i].yaw + s * std::remainder(path[i + 1].yaw - path[i].yaw, 2.0 * M_PI)};
      EXPECT_FALSE(planner.collides(X, true)) << "segment " << i << " at " << X.x << ", " << X.y << ", " << X.yaw;
    }
  }
}

TEST(OmplPlanner, PlansAroundABoxBetweenTheBaseAndTheGoal) {
  // A 0.4 m x 2 m box across the straight line from (0, 0) to (4, 0).
  auto planner = plannerWith(wall(1.8, 2.2, -1.0, 1.0));
  const VelocityCommand cmd = planOnce(*planner, Pose2{}, goalAt(4.0, 0.0));
  EXPECT_EQ(planner->lastCycle().status, OmplStatus::kFollowing);
  EXPECT_TRUE(planner->lastCycle().replanned);
  EXPECT_EQ(planner->lastCycle().static_cells, 4 * 20 * 5);
  const std::vector<Pose2>& path = planner->path();
  ASSERT_GE(path.size(), 3u);  // the straight line is blocked: at least one corner
  EXPECT_NEAR(path.front().x, 0.0, 1e-9);
  EXPECT_NEAR(path.back().x, 4.0, 0.15);
  EXPECT_NEAR(path.back().y, 0.0, 0.15);
  expectPathFree(*planner);
  EXPECT_TRUE(planner->collides(Pose2{2.0, 0.0, 0.0}, false));
  double widest = 0.0;
  for (const Pose2& X : planner->path()) widest = std::max(widest, std::abs(X.y));
  EXPECT_GT(widest, 1.0);  // beyond the box's end
  EXPECT_GT(std::hypot(cmd.vx_mps, cmd.vy_mps), 0.1);
  EXPECT_LE(std::abs(cmd.vx_mps), 1.0);
  EXPECT_LE(std::abs(cmd.vy_mps), 0.5);
  EXPECT_LE(std::abs(cmd.yaw_rate_radps), 1.0);
}

TEST(OmplPlanner, PlansAroundAnInflatedPerson) {
  auto planner = plannerWith({}, 1, OmplPlannerParams{}, std::make_unique<StandingPerson>(Eigen::Vector2d(2.0, 0.0)));
  planOnce(*planner, Pose2{}, goalAt(4.0, 0.0));
  EXPECT_EQ(planner->lastCycle().people_boxes, 1);
  expectPathFree(*planner);
  // 0.25 m half width + 0.3 m inflation + half the footprint's width: the straight line is blocked.
  EXPECT_TRUE(planner->collides(Pose2{2.0, 0.75, 0.0}, true));
  EXPECT_FALSE(planner->collides(Pose2{2.0, 0.75, 0.0}, false));
}

TEST(OmplPlanner, EqualSeedsGiveEqualPathsAndOthersDiffer) {
  auto first = plannerWith(wall(1.8, 2.2, -1.0, 1.0), 7);
  auto again = plannerWith(wall(1.8, 2.2, -1.0, 1.0), 7);
  auto other = plannerWith(wall(1.8, 2.2, -1.0, 1.0), 8);
  for (OmplPlanner* p : {first.get(), again.get(), other.get()}) planOnce(*p, Pose2{}, goalAt(4.0, 0.0));
  ASSERT_EQ(first->path().size(), again->path().size());
  for (std::size_t i = 0; i < first->path().size(); ++i) {
    EXPECT_EQ(first->path()[i].x, again->path()[i].x);
    EXPECT_EQ(first->path()[i].y, again->path()[i].y);
    EXPECT_EQ(first->path()[i].yaw, again->path()[i].yaw);
  }
  bool differs = first->path().size() != other->path().size();
  for (std::size_t i = 0; !differs && i < first->path().size(); ++i) differs = first->path()[i].y != other->path()[i].y;
  EXPECT_TRUE(differs);
}

TEST(OmplPlanner, ItsControllerDrivesAKinematicBaseToTheGoalWithoutContact) {
  auto planner = plannerWith(wall(1.8, 2.2, -1.0, 1.0), 3);
  const SensorSuite suite = anymal();
  Pose2 X{0.0, 0.0, 0.0};
  const FollowGoal goal = goalAt(4.0, 0.3, 0.5);
  const double dt = 0.02;
  int replans = 0;
  for (int k = 0; k < 1500; ++k) {  // 30 s at 50 Hz
    const VelocityCommand c = planOnce(*planner, X, goal, secondsToNs(k * dt));
    ASSERT_NE(planner->lastCycle().status, OmplStatus::kNoPath) << "at " << k * dt << " s";
    ASSERT_LE(std::abs(c.vx_mps), suite.limits.max_vx_mps);
    ASSERT_LE(std::abs(c.vy_mps), suite.limits.max_vy_mps);
    ASSERT_LE(std::abs(c.yaw_rate_radps), suite.limits.max_yaw_rate_radps);
    replans += planner->lastCycle().replanned ? 1 : 0;
    const double cy = std::cos(X.yaw), sy = std::sin(X.yaw);
    X.x += (cy * c.vx_mps - sy * c.vy_mps) * dt;
    X.y += (sy * c.vx_mps + cy * c.vy_mps) * dt;
    X.yaw += c.yaw_rate_radps * dt;
    ASSERT_FALSE(planner->collides(X, false)) << "contact at " << X.x << ", " << X.y << " after " << k * dt << " s";
    if (planner->lastCycle().status == OmplStatus::kReached && std::abs(std::remainder(X.yaw - 0.5, 2 * M_PI)) < 0.05)
      break;
  }
  EXPECT_EQ(planner->lastCycle().status, OmplStatus::kReached);
  EXPECT_LT(std::hypot(X.x - 4.0, X.y - 0.3), 0.2);
  EXPECT_NEAR(std::remainder(X.yaw - 0.5, 2 * M_PI), 0.0, 0.05);
  EXPECT_GT(replans, 5);  // replanned at its period (0.2 s) along the way
}

TEST(OmplPlanner, AnUnreachableGoalStopsTheBase) {
  // The goal (4, 0) inside a closed 3 m x 3 m pen of 0.2 m walls.
  std::vector<Obstacle> pen = wall(2.5, 5.5, -1.5, -1.3);
  for (const auto& side : {wall(2.5, 5.5, 1.3, 1.5), wall(2.5, 2.7, -1.3, 1.3), wall(5.3, 5.5, -1.3, 1.3)})
    pen.insert(pen.end(), side.begin(), side.end());
  OmplPlannerParams p;
  p.max_iterations = 300;
  auto planner = plannerWith(pen, 1, p);
  for (int k = 0; k < 12; ++k) {  // 0.22 s at 50 Hz: it tries at 0 and 0.2 s (replan_period_s)
    const VelocityCommand c = planOnce(*planner, Pose2{}, goalAt(4.0, 0.0), secondsToNs(0.02 * k));
    EXPECT_EQ(planner->lastCycle().status, OmplStatus::kNoPath);
    EXPECT_STREQ(omplStatusName(planner->lastCycle().status), "no_path");
    EXPECT_EQ(planner->lastCycle().replanned, k == 0 || k == 10) << k;
    EXPECT_EQ(planner->lastCycle().iterations, k == 0 || k == 10 ? 300 : 0);
    EXPECT_TRUE(planner->path().empty());
    EXPECT_EQ(c.vx_mps, 0.0);
    EXPECT_EQ(c.vy_mps, 0.0);
    EXPECT_EQ(c.yaw_rate_radps, 0.0);
  }
}

TEST(OmplPlanner, AGoalInsideAnObstacleMovesTowardsTheBase) {
  auto planner = plannerWith(wall(3.5, 4.5, -0.5, 0.5));
  planOnce(*planner, Pose2{}, goalAt(4.0, 0.0));
  EXPECT_EQ(planner->lastCycle().status, OmplStatus::kFollowing);
  ASSERT_FALSE(planner->path().empty());
  EXPECT_LT(planner->path().back().x, 3.5 - 0.465);
  EXPECT_GT(planner->path().back().x, 3.5 - 0.465 - 0.05 - 0.15 - 0.06);
  expectPathFree(*planner);
}

TEST(OmplPlanner, ABlockedStartStopsAndAMarginOnlyContactStillPlans) {
  auto blocked = plannerWith(wall(-0.1, 0.1, -0.1, 0.1));  // under the base
  VelocityCommand c = planOnce(*blocked, Pose2{}, goalAt(4.0, 0.0));
  EXPECT_EQ(blocked->lastCycle().status, OmplStatus::kStartBlocked);
  EXPECT_TRUE(blocked->path().empty());
  EXPECT_EQ(c.vx_mps, 0.0);
  EXPECT_EQ(c.yaw_rate_radps, 0.0);
  // A cell 0.03 m behind the base's rear (inside the 0.05 m margin, outside the footprint).
  auto close = plannerWith({{Eigen::Vector3d(-0.465 - 0.03 - 0.05, 0.0, 0.3), 0.1}});
  c = planOnce(*close, Pose2{}, goalAt(3.0, 0.0));
  EXPECT_EQ(close->lastCycle().status, OmplStatus::kFollowing);
  EXPECT_TRUE(close->lastCycle().without_margins);
  EXPECT_GT(c.vx_mps, 0.0);
}

TEST(OmplPlanner, WithoutAGoalItStops) {
  auto planner = plannerWith(wall(1.8, 2.2, -1.0, 1.0));
  planOnce(*planner, Pose2{}, goalAt(4.0, 0.0));
  ASSERT_FALSE(planner->path().empty());
  const VelocityCommand c = planOnce(*planner, Pose2{}, FollowGoal{}, secondsToNs(0.02));
  EXPECT_EQ(planner->lastCycle().status, OmplStatus::kNoGoal);
  EXPECT_TRUE(planner->path().empty());
  EXPECT_EQ(planner->obstacleCellsUsed(), 400);
  EXPECT_EQ(c.vx_mps, 0.0);
  EXPECT_EQ(c.vy_mps, 0.0);
  EXPECT_EQ(c.yaw_rate_radps, 0.0);
}

TEST(OmplPlanner, RrtStarAlsoPlansAroundTheBox) {
  OmplPlannerParams p;
  p.algorithm = OmplAlgorithm::kRrtStar;
  p.max_iterations = 400;
  auto planner = plannerWith(wall(1.8, 2.2, -1.0, 1.0), 2, p);
  planOnce(*planner, Pose2{}, goalAt(4.0, 0.0));
  EXPECT_EQ(planner->lastCycle().status, OmplStatus::kFollowing);
  EXPECT_GT(planner->lastCycle().iterations, 399);  // RRT* uses the whole budget
  expectPathFree(*planner);
}

std::string paramMessage(const OmplMapPlannerParams& p) {
  try {
    p.validate();
  } catch (const ParamError& e) {
    return e.what();
  }
  return "no error";
}

TEST(OmplPlannerParams, BadValuesNameTheField) {
  const OmplMapPlannerParams good;
  EXPECT_EQ(paramMessage(good), "no error");
  OmplMapPlannerParams bad = good;
  bad.max_iterations = 0;
  EXPECT_EQ(paramMessage(bad), "max_iterations: expected an integer in [1, 100000], got 0");
  bad = good;
  bad.time_budget_s = 0.0;
  EXPECT_EQ(paramMessage(bad), "time_budget_s: expected a number in (0, 10], got 0");
  bad = good;
  bad.people_inflation_m = -0.1;
  EXPECT_EQ(paramMessage(bad), "people_inflation_m: expected a number in [0, 5], got -0.1");
  bad = good;
  bad.lookahead_m = std::nan("");
  EXPECT_EQ(paramMessage(bad), "lookahead_m: expected a number in (0, 10], got nan");
  bad = good;
  bad.validity_resolution_m = 0.0;
  EXPECT_EQ(paramMessage(bad), "validity_resolution_m: expected a number in [0.001, 1], got 0");
  bad = good;
  bad.map.resolution_m = 0.0;
  EXPECT_EQ(paramMessage(bad), "map.resolution_m: expected a number in [0.01, 2], got 0");
  bad = good;
  bad.perception.leader_radius_m = 11.0;
  EXPECT_EQ(paramMessage(bad), "perception.leader_radius_m: expected a number in [0, 10], got 11");
  try {
    makeOmplMapPlanner(bad, anymal(), 1);
    FAIL() << "accepted bad params";
  } catch (const ParamError& e) {
    EXPECT_STREQ(e.what(), "perception.leader_radius_m: expected a number in [0, 10], got 11");
  }
}

TEST(OmplPlanner, NeedsBothSourcesAndAFootprint) {
  auto message = [](std::unique_ptr<leash::navigation::ObstacleSource> o,
                    std::unique_ptr<leash::navigation::PeopleSource> p, const SensorSuite& suite) {
    try {
      OmplPlanner planner(OmplPlannerParams{}, suite, std::move(o), std::move(p), 1);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message(nullptr, std::make_unique<NoPeopleSource>(), anymal()), "OmplPlanner: no obstacle source");
  EXPECT_EQ(message(std::make_unique<FixedObstacleSource>(std::vector<Obstacle>{}), nullptr, anymal()),
            "OmplPlanner: no people source");
  SensorSuite flat = anymal();
  flat.footprint.height_m = 0.0;
  EXPECT_EQ(message(std::make_unique<FixedObstacleSource>(std::vector<Obstacle>{}), std::make_unique<NoPeopleSource>(),
                    flat),
            "OmplPlanner: the footprint needs a length, width and height > 0, got 0.93 x 0.53 x 0 m");
}

}  // namespace
}  // namespace leash::baselines::navigation

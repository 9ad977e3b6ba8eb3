// Registers the example planner with leash's planner registry when the program starts: the spec then
// chooses it as `pipeline.planner.type: straight_to_goal`. This file is part of the static library
// custom_planner, which leash_add_executable links whole, so this initialiser is kept although
// nothing refers to it.
#include <memory>

#include <leash/experiments/components.h>

#include "custom_planner/straight_planner.h"

namespace {

const bool kRegistered = [] {
  leash::experiments::registry<leash::navigation::LocalPlanner>().add<custom_planner::StraightPlannerParams>(
      "straight_to_goal", "example from examples/custom_planner: straight at the follow goal under a speed limit, no avoidance",
      [](const custom_planner::StraightPlannerParams& p, const leash::experiments::ComponentContext& c) {
        return std::make_unique<custom_planner::StraightPlanner>(p, c.suite.limits);
      });
  return true;
}();

}  // namespace

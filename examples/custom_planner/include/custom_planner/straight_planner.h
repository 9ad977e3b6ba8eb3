#pragma once
/// @file straight_planner.h
/// An example of a user's own local planner, built outside the leash tree against the installed
/// package: it drives straight at the follow goal (turning towards it first), no faster than its own
/// speed limit, and stops within a tolerance of the goal. It avoids nothing.

#include <leash/core/messages.h>
#include <leash/core/params.h>
#include <leash/navigation/local_planner.h>

namespace custom_planner {

/// `pipeline.planner: {type: straight_to_goal, straight_to_goal: {...}}`.
struct StraightPlannerParams {
  double max_speed_mps = 0.5;    ///< speed limit of the forward command [m/s]
  double gain_per_s = 1.0;       ///< forward speed per metre to the goal [1/s]
  double yaw_gain_per_s = 2.0;   ///< yaw rate per radian of bearing to the goal [1/s]
  double tolerance_m = 0.1;      ///< within this distance of the goal the base stands still [m]
  double turn_first_deg = 45.0;  ///< above this bearing to the goal the base turns in place [deg]

  /// Every field once: YAML key, documentation line, range (leash's Params reflection).
  template <class V>
  void visit(V& v) {
    v.field("max_speed_mps", max_speed_mps, "speed limit of the forward command [m/s]", leash::params::inRange(0, 3));
    v.field("gain_per_s", gain_per_s, "forward speed command per metre to the goal [1/s]",
            leash::params::inRange(0, 20));
    v.field("yaw_gain_per_s", yaw_gain_per_s, "yaw-rate command per radian of bearing to the goal [1/s]",
            leash::params::inRange(0, 50));
    v.field("tolerance_m", tolerance_m, "within this distance of the goal the base stands still [m]",
            leash::params::inRange(0, 5));
    v.field("turn_first_deg", turn_first_deg,
            "with the goal more than this far off the heading the base only turns [deg]",
            leash::params::inRange(0, 180));
  }
  /// Throws leash::ParamError naming the field out of its range.
  void validate() const { leash::params::checkFields(*this); }
};

/// The planner. Zero command while the goal is invalid (the tracker has no leader position).
class StraightPlanner final : public leash::navigation::LocalPlanner {
 public:
  /// `limits` are the base's (SensorSuite::limits); the command never exceeds them nor
  /// params.max_speed_mps. Throws leash::ParamError for invalid params.
  StraightPlanner(const StraightPlannerParams& params, const leash::BaseLimits& limits);
  leash::VelocityCommand plan(const leash::navigation::PlannerInput& input) override;

 private:
  StraightPlannerParams p_;
  leash::BaseLimits limits_;
};

}  // namespace custom_planner

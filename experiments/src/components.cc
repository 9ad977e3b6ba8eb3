// The built-in leader trackers, follow set-points and local planners (components.h). One line per
// component: its name, what it is, and how to build it from its own Params.
#include "leash/experiments/components.h"

#include <stdexcept>

#include "leash/aoa/estimator.h"
#include "leash/baselines/navigation/beacon_follower.h"
#include "leash/baselines/navigation/ompl_planner.h"
#include "leash/baselines/tracking/beacon_only.h"
#include "leash/baselines/tracking/nearest_person.h"
#include "leash/navigation/map_sources.h"
#include "leash/navigation/set_point.h"
#include "leash/pipeline/oracles.h"
#include "leash/tracking/fusion_tracker.h"

namespace leash::experiments {

using navigation::LocalPlanner;
using navigation::SetPoint;
using tracking::LeaderTracker;

ComponentRegistry<LeaderTracker>& registryOf(const LeaderTracker*) {
  static ComponentRegistry<LeaderTracker> r = [] {
    ComponentRegistry<LeaderTracker> reg("tracker");
    reg.add<baselines::tracking::BeaconOnlyParams>(
        "beacon_only",
        "the related work's tracker: AoA bearing (estimator chosen by name, median filter) and the LiDAR range in a "
        "narrow sector around it; no vision, no identity",
        [](const baselines::tracking::BeaconOnlyParams& p, const ComponentContext& c) {
          if (!c.suite.has_aoa)
            throw std::invalid_argument("the beacon-only tracker needs an AoA sensor, and the robot has none");
          return std::make_unique<baselines::tracking::BeaconOnlyTracker>(p, c.suite,
                                                                          registry<aoa::Estimator>().make(p.estimator, c));
        });
    reg.add<tracking::FusionTrackerParams>(
        "paper",
        "the paper's tracker: person boxes gated by the AoA bearing (estimator chosen by name), the box's first large "
        "mass in the LiDAR scan, a constant-velocity EKF in O on the leader's KD-tree-matched points, restarted when "
        "the AoA bearing and the track diverge",
        [](const tracking::FusionTrackerParams& p, const ComponentContext& c) {
          return std::make_unique<tracking::FusionTracker>(
              p, c.suite, c.suite.has_aoa ? registry<aoa::Estimator>().make(p.estimator, c) : nullptr);
        });
    reg.add<tracking::NoAoaTrackerParams>(
        "no_aoa",
        "the ablation: the paper's tracker with the AoA check off after the first lock (no divergence monitoring, "
        "re-selection takes the nearest person)",
        [](const tracking::NoAoaTrackerParams& p, const ComponentContext& c) {
          return std::make_unique<tracking::FusionTracker>(
              p, c.suite, c.suite.has_aoa ? registry<aoa::Estimator>().make(p.estimator, c) : nullptr);
        });
    reg.add<tracking::PaperCandidatesTrackerParams>(
        "paper_candidates",
        "beyond the paper: the paper's tracker on the estimator's bearing candidates (candidates estimator by "
        "default): a box within the gate of any candidate, scored by its angle plus a penalty for a weaker "
        "candidate; the divergence monitor takes the nearest candidate",
        [](const tracking::PaperCandidatesTrackerParams& p, const ComponentContext& c) {
          return std::make_unique<tracking::FusionTracker>(
              p, c.suite, c.suite.has_aoa ? registry<aoa::Estimator>().make(p.estimator, c) : nullptr);
        });
    reg.add<baselines::tracking::NearestPersonParams>(
        "nearest_person",
        "vision and LiDAR without the beacon: the nearest person box's first large mass in the LiDAR scan, at every "
        "update; no identity",
        [](const baselines::tracking::NearestPersonParams& p, const ComponentContext& c) {
          return std::make_unique<baselines::tracking::NearestPersonTracker>(p, c.suite);
        });
    reg.add<pipeline::OracleLeaderParams>(
        "oracle_leader", "the true leader (ground truth), with optional position noise and latency",
        [](const pipeline::OracleLeaderParams& p, const ComponentContext& c) {
          return std::make_unique<pipeline::OracleLeaderTracker>(p, c.seed);
        });
    return reg;
  }();
  return r;
}

ComponentRegistry<SetPoint>& registryOf(const SetPoint*) {
  static ComponentRegistry<SetPoint> r = [] {
    ComponentRegistry<SetPoint> reg("follow set-point");
    reg.add<navigation::FollowSetPointParams>(
        "paper", "the paper's set point: a set distance and angle from the leader, relative to its heading",
        [](const navigation::FollowSetPointParams& p, const ComponentContext&) {
          return std::make_unique<navigation::FollowSetPoint>(p);
        });
    return reg;
  }();
  return r;
}

ComponentRegistry<LocalPlanner>& registryOf(const LocalPlanner*) {
  static ComponentRegistry<LocalPlanner> r = [] {
    ComponentRegistry<LocalPlanner> reg("planner");
    reg.add<baselines::navigation::BeaconFollowerParams>(
        "beacon_only", "the related work's follower: turn to the leader and hold the set distance, no avoidance",
        [](const baselines::navigation::BeaconFollowerParams& p, const ComponentContext& c) {
          return std::make_unique<baselines::navigation::BeaconFollower>(p, c.suite.limits);
        });
    reg.add<navigation::RmpMapPlannerParams>(
        "rmp",
        "the paper's planner: RMPs on the multi-resolution occupancy map fused from the depth images and on "
        "people's 3D boxes lifted from the detections",
        [](const navigation::RmpMapPlannerParams& p, const ComponentContext& c) {
          return navigation::makeRmpMapPlanner(p, c.suite, navigation::MapQuery::kMultiResolution);
        });
    reg.add<navigation::RmpMapPlannerParams>(
        "rmp_flat", "the ablation: the RMP planner with the map's single-resolution obstacle query",
        [](const navigation::RmpMapPlannerParams& p, const ComponentContext& c) {
          return navigation::makeRmpMapPlanner(p, c.suite, navigation::MapQuery::kFlat);
        });
    reg.add<pipeline::OracleFollowerParams>(
        "oracle_follower",
        "drives behind the true leader (ground truth: its set point, or its own path some distance back), so every "
        "tracker of a tracking experiment sees the same robot motion",
        [](const pipeline::OracleFollowerParams& p, const ComponentContext& c) {
          return std::make_unique<pipeline::OracleFollowerPlanner>(p, c.suite.limits);
        });
    reg.add<baselines::navigation::OmplMapPlannerParams>(
        "ompl",
        "the sampling baseline: OMPL RRTConnect (or RRT*) in SE(2) with FCL footprint checks on the same map and "
        "people boxes as rmp, replanned at a set rate, followed by pure pursuit",
        [](const baselines::navigation::OmplMapPlannerParams& p, const ComponentContext& c) {
          return baselines::navigation::makeOmplMapPlanner(p, c.suite, c.seed);
        });
    reg.add<pipeline::OraclePathParams>(
        "oracle_path", "a scripted pure-pursuit drive along fixed world waypoints on the true pose (a test driver)",
        [](const pipeline::OraclePathParams& p, const ComponentContext&) {
          return std::make_unique<pipeline::OraclePathPlanner>(p);
        });
    return reg;
  }();
  return r;
}

namespace {

template <class I>
void listInto(std::vector<ComponentListing>& out, const std::string& spec_key) {
  const ComponentRegistry<I>& r = registry<I>();
  for (const auto& name : r.names()) out.push_back({r.role(), spec_key, name, r.description(name), r.readsTruth(name)});
}

}  // namespace

std::vector<ComponentListing> listComponents() {
  std::vector<ComponentListing> out;
  listInto<aoa::Estimator>(out, "estimator: {type: NAME, NAME: {...}}");
  listInto<LeaderTracker>(out, "pipeline.tracker: {type: NAME, NAME: {...}}");
  listInto<SetPoint>(out, "pipeline.follow: {type: NAME, NAME: {...}}");
  listInto<LocalPlanner>(out, "pipeline.planner: {type: NAME, NAME: {...}}");
  return out;
}

}  // namespace leash::experiments

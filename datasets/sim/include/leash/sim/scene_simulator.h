#pragma once
/// @file scene_simulator.h
/// The closed-loop simulated source: one scene (scene.h) advanced on a simulated clock.
///
/// Scheduling. Time advances in physics steps of 1 / physics_rate_hz. A step applies the command to
/// the base (first-order lag and limits, robot.h), moves the people (people.h), then lets every sensor
/// whose next nominal time k / rate_hz has been reached capture from the state at the END of the step
/// (its message is stamped with that time), queues the message for delivery at stamp + latency, and
/// delivers every queued message whose delivery time is at or before the step's end. Sensors: the
/// odometry (robot.odometry.rate_hz), the LiDAR (model.rate_hz), each depth camera (its rate_hz) with
/// the person detector on the same image (detector.latency_s), and the AoA sensor (aoa.rate_hz).
/// Ground truth (GroundTruth, with FCL clearances from collision.h) is produced at every step.
///
/// Randomness: every component draws from its own named stream of the run's seed ("people/...",
/// "robot/odometry...", "sensors/lidar", "sensors/depth/<camera>", "sensors/detector/<camera>",
/// "rf/..."), so switching a sensor off does not change what the others produce.
///
/// Runtime: every sensor call and every physics step is timed with the thread's CPU clock
/// (`timings()`), which the `scene` experiment kind turns into runtime metrics.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "leash/core/messages.h"
#include "leash/sim/collision.h"
#include "leash/sim/depth_camera.h"
#include "leash/sim/lidar.h"
#include "leash/sim/people.h"
#include "leash/sim/person_detector.h"
#include "leash/sim/ray_caster.h"
#include "leash/sim/rf_world.h"
#include "leash/sim/robot.h"
#include "leash/sim/scene.h"
#include "leash/sim/world.h"

namespace leash::sim {

/// CPU time of every call of each simulated component during an episode [s per call].
struct SceneTimings {
  std::vector<double> physics_s;   ///< robot + people integration and the clearance query, per step
  std::vector<double> lidar_s;     ///< one LiDAR revolution
  std::vector<double> depth_s;     ///< one depth image (one camera)
  std::vector<double> detector_s;  ///< one detector call (one camera image)
  std::vector<double> rf_s;        ///< one AoA TDM cycle
  double total_s = 0.0;            ///< CPU time of all step() calls

  /// Every per-call series above with its component name ("physics", "lidar", "depth", "detector",
  /// "rf"): the one list of the simulator's timed components (runtime_<name>_{p50,p95,max}_ms).
  std::vector<std::pair<std::string, const std::vector<double>*>> perComponent() const {
    return {{"physics", &physics_s}, {"lidar", &lidar_s}, {"depth", &depth_s}, {"detector", &detector_s}, {"rf", &rf_s}};
  }
};

/// The simulator (a leash::Source). Not thread-safe; one per run.
class SceneSimulator final : public Source {
 public:
  /// Builds the world, people, robot and sensors. Throws ParamError (field path relative to the
  /// scene section) for invalid parameters and InputError for an unreadable replay file.
  SceneSimulator(const SceneParams& params, std::uint64_t seed);
  ~SceneSimulator() override;
  SceneSimulator(const SceneSimulator&) = delete;
  SceneSimulator& operator=(const SceneSimulator&) = delete;

  const SensorSuite& sensors() const override { return suite_; }
  TimeNs stepNs() const override { return step_ns_; }
  TimeNs now() const override { return now_ns_; }
  bool done() const override { return now_ns_ >= end_ns_; }
  bool closedLoop() const override { return true; }
  bool hasGroundTruth() const override { return true; }
  /// Source::step. The LiDAR scans and depth images `frame` holds from the previous call are taken
  /// back and their memory reused (pass the same frame every step to avoid allocations).
  void step(const VelocityCommand& command, SensorFrame& frame, GroundTruth* truth) override;

  /// Ground truth of the current state (what step() fills), e.g. for the initial state.
  GroundTruth groundTruth();
  /// Source::currentTruth: always the current state.
  bool currentTruth(GroundTruth& truth) override;
  /// The validated parameters.
  const SceneParams& params() const { return params_; }
  /// The world (static geometry and people bodies at their current positions).
  const World& world() const { return *world_; }
  /// The people.
  const People& people() const { return *people_; }
  /// The robot base (true pose and twist).
  const RobotBase& robot() const { return *robot_; }
  /// Per-call CPU times so far.
  const SceneTimings& timings() const { return timings_; }
  /// Number of steps of the whole episode: ceil(duration_s * physics_rate_hz).
  std::int64_t totalSteps() const { return total_steps_; }
  /// Position of the beacon in W [m], or nullopt without a leader.
  std::optional<Eigen::Vector3d> beaconPositionW() const;

 private:
  struct Pending;
  void capture(TimeNs t_ns);
  void deliver(SensorFrame& frame);
  void fillTruth(GroundTruth& truth);

  SceneParams params_;
  TimeNs step_ns_ = 0;
  TimeNs now_ns_ = 0;
  TimeNs end_ns_ = 0;
  std::int64_t total_steps_ = 0;
  std::unique_ptr<World> world_;
  std::unique_ptr<People> people_;
  std::unique_ptr<RobotBase> robot_;
  std::unique_ptr<RayCaster> caster_;
  std::unique_ptr<CollisionWorld> collision_;
  std::unique_ptr<Lidar> lidar_;
  std::vector<DepthCamera> cameras_;
  std::vector<PersonDetector> detectors_;
  std::unique_ptr<RfWorldChannel> rf_;
  SensorSuite suite_;
  // Nominal time of each sensor's next capture [ns]
  // (capture k of a sensor is due at round(k * 1e9 / rate_hz); the counters avoid drift).
  TimeNs next_odometry_ns_ = 0, next_lidar_ns_ = 0, next_aoa_ns_ = 0;
  std::int64_t odometry_count_ = 0, lidar_count_ = 0, aoa_count_ = 0;
  std::vector<TimeNs> next_camera_ns_;
  std::vector<std::int64_t> camera_count_;
  std::unique_ptr<Pending> pending_;
  SceneTimings timings_;
  // Buffers handed back by the caller's previous frame, reused by the next captures.
  std::vector<LidarScan> lidar_pool_;
  std::vector<DepthImage> depth_pool_;
};

}  // namespace leash::sim

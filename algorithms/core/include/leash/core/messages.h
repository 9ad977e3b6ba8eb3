#pragma once
/// @file messages.h
/// The messages that flow between a data source (simulator or recorded episode) and the pipeline:
/// what the robot's sensors deliver (`SensorFrame`), what the pipeline commands (`VelocityCommand`),
/// the static description of the sensor suite (`SensorSuite`), and the simulator's ground truth
/// (`GroundTruth`, which only the metrics may read, never an algorithm).
///
/// Frames: W the world (z up, ground z_W = 0); R the robot base frame (x forward, y left, z up, origin
/// on the ground below the base centre); O the odometry frame (where the robot's odometry started;
/// drifts away from W); L the LiDAR frame, C a camera's optical frame (z along the optical axis, x
/// right, y down), A the AoA array frame (leash/core/aoa_sensor.h).
///
/// Time: every message carries its capture time `t_ns` (when the sensor measured). A source delivers
/// it `latency` later, in the `SensorFrame` of the step whose end time is the first one at or after
/// capture + latency; `SensorFrame::t_ns` is that delivery time.

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "leash/core/aoa_sensor.h"
#include "leash/core/camera_intrinsics.h"
#include "leash/core/lidar_description.h"
#include "leash/core/pose.h"
#include "leash/core/time.h"

namespace leash {

/// A body-frame velocity command for the base (frame R), what a local planner outputs.
struct VelocityCommand {
  double vx_mps = 0.0;          ///< forward velocity [m/s]
  double vy_mps = 0.0;          ///< leftward velocity [m/s]
  double yaw_rate_radps = 0.0;  ///< yaw rate, counter-clockwise seen from above [rad/s]
};

/// The robot's odometry: the pose of R in the odometry frame O and the measured body-frame twist.
struct Odometry {
  TimeNs t_ns = 0;              ///< capture time
  Pose2 X_OR;                   ///< pose of the base in the odometry frame [m, rad]
  double vx_mps = 0.0;          ///< measured forward velocity in R [m/s]
  double vy_mps = 0.0;          ///< measured leftward velocity in R [m/s]
  double yaw_rate_radps = 0.0;  ///< measured yaw rate [rad/s]
};

/// COCO class id of "person" (the only class the paper's detector is used for).
inline constexpr int kPersonClassId = 0;

/// One 2D detection (a YOLO-style box) in the pixel coordinates of one camera's image: u to the
/// right, v down, pixel centres at integer coordinates (leash/core/camera_intrinsics.h).
struct Detection2D {
  float u_min = 0.0f;          ///< left edge [px]
  float v_min = 0.0f;          ///< top edge [px]
  float u_max = 0.0f;          ///< right edge [px]
  float v_max = 0.0f;          ///< bottom edge [px]
  float score = 0.0f;          ///< confidence in [0, 1]
  int class_id = kPersonClassId;  ///< COCO class id; 0 = person
  /// Simulation ground truth: id of the body this box was drawn from, -1 for a false positive or
  /// unknown (recorded data). Metrics may read it; algorithms must not.
  int truth_id = -1;
};

/// The detections of one camera image.
struct DetectionFrame {
  TimeNs t_ns = 0;                     ///< capture time of the image the detector ran on
  int camera = 0;                      ///< index into SensorSuite::cameras
  std::vector<Detection2D> detections;  ///< possibly empty
};

/// One depth image of one camera.
struct CameraDepthFrame {
  int camera = 0;    ///< index into SensorSuite::cameras
  DepthImage image;  ///< image.t_ns is the capture time
};

/// Everything a source delivers in one step (possibly nothing). Within each vector, messages are in
/// the order they were captured (ties: by sensor index).
struct SensorFrame {
  TimeNs t_ns = 0;                         ///< delivery time: the end of the step
  std::vector<Odometry> odometry;          ///< odometry messages
  std::vector<LidarScan> lidar;            ///< full LiDAR revolutions
  std::vector<CameraDepthFrame> depth;     ///< depth images
  std::vector<DetectionFrame> detections;  ///< person detector outputs
  std::vector<AoaCycle> aoa;               ///< raw TDM cycles of the AoA sensor
  /// Empties every vector (t_ns unchanged).
  void clear();
  /// True if no message was delivered.
  bool empty() const;
};

/// The LiDAR as mounted on the robot.
struct LidarInfo {
  LidarDescription model;          ///< scan pattern and range limits
  Pose3 X_RL;                      ///< sensor frame in the robot frame
  double range_noise_std_m = 0.0;  ///< std of the range noise [m] (0 if unknown)
  TimeNs latency_ns = 0;           ///< capture-to-delivery latency
};

/// A depth camera (with its person detector) as mounted on the robot.
struct CameraInfo {
  std::string name;                ///< e.g. "front"
  CameraIntrinsics intrinsics;     ///< pinhole model of the depth (and detection) image
  Pose3 X_RC;                      ///< optical frame in the robot frame
  double rate_hz = 15.0;           ///< frame rate [Hz]
  double min_range_m = 0.0;        ///< depths below are invalid [m]
  double max_range_m = 0.0;        ///< depths beyond are invalid [m]
  TimeNs latency_ns = 0;           ///< depth image capture-to-delivery latency
  bool has_detector = false;       ///< a person detector runs on this camera's images
  TimeNs detector_latency_ns = 0;  ///< detection capture-to-delivery latency (inference time)
};

/// The AoA sensor as mounted on the robot (what an estimator may know of it).
struct AoaSensorInfo {
  ArrayGeometry geometry;            ///< nominal element positions, frame A
  TdmSchedule schedule;              ///< slot schedule of every cycle
  Pose3 X_RA;                        ///< array frame in the robot frame
  double rate_hz = 5.0;              ///< cycles delivered per second [Hz]
  double sample_rate_hz = 1e6;       ///< complex sample rate [Hz]
  double center_frequency_hz = 0.0;  ///< receiver LO frequency [Hz]
  double carrier_frequency_hz = 0.0;  ///< nominal beacon carrier [Hz]
  TimeNs latency_ns = 0;             ///< capture-to-delivery latency
};

/// The robot's rectangular footprint (the collision geometry of the base), centred on R.
struct FootprintInfo {
  double length_m = 0.0;  ///< extent along x_R [m]
  double width_m = 0.0;   ///< extent along y_R [m]
  double height_m = 0.0;  ///< extent along z_R, from the ground [m]
};

/// The base's velocity and acceleration limits: what a planner may command and how fast the base can
/// change its twist. Commands beyond the velocity limits are clamped by the base.
struct BaseLimits {
  double max_vx_mps = 0.0;            ///< |forward velocity| limit [m/s]
  double max_vy_mps = 0.0;            ///< |leftward velocity| limit [m/s]; 0 = no sideways motion
  double max_yaw_rate_radps = 0.0;    ///< |yaw rate| limit [rad/s]
  double max_accel_mps2 = 0.0;        ///< limit of the planar acceleration's magnitude [m/s^2]
  double max_yaw_accel_radps2 = 0.0;  ///< |yaw acceleration| limit [rad/s^2]
};

/// The static description of a source's robot and sensors.
struct SensorSuite {
  double odometry_rate_hz = 0.0;      ///< odometry messages per second [Hz]; 0 = none
  TimeNs odometry_latency_ns = 0;     ///< odometry capture-to-delivery latency
  bool has_lidar = false;             ///< a LiDAR is present (`lidar` is meaningful)
  LidarInfo lidar;                    ///< the LiDAR
  std::vector<CameraInfo> cameras;    ///< depth cameras, index = CameraDepthFrame::camera
  bool has_aoa = false;               ///< an AoA sensor is present (`aoa` is meaningful)
  AoaSensorInfo aoa;                  ///< the AoA sensor
  FootprintInfo footprint;            ///< the base's collision box
  BaseLimits limits;                  ///< the base's velocity and acceleration limits (all 0 if unknown)
};

/// Ground truth of one person at one instant (simulation, or annotated recordings).
struct PersonTruth {
  int id = 0;                                      ///< body id (matches Detection2D::truth_id)
  Eigen::Vector2d p_W = Eigen::Vector2d::Zero();   ///< ground position of the body axis [m]
  Eigen::Vector2d v_W = Eigen::Vector2d::Zero();   ///< velocity [m/s]
  double radius_m = 0.0;                           ///< body radius [m]
  double height_m = 0.0;                           ///< body height [m]
  bool is_leader = false;                          ///< carries the beacon
};

/// The world as it is at the end of a step. Read by metrics only.
struct GroundTruth {
  TimeNs t_ns = 0;                                   ///< time of this state
  Pose2 X_WR;                                        ///< true base pose [m, rad]
  /// Pose of the odometry frame O in W (where the odometry started): an estimate kept in O is scored
  /// in W as X_WO * p_O. Constant over an episode.
  Pose2 X_WO;
  VelocityCommand v_R;                               ///< true body-frame twist
  std::vector<PersonTruth> people;                   ///< every person present
  int leader_id = -1;                                ///< id of the leader, -1 if none
  Eigen::Vector3d p_W_beacon = Eigen::Vector3d::Zero();  ///< beacon position [m] (if a leader exists)
  /// Surface-to-surface distance from the footprint to the nearest static obstacle [m]; 0 when in
  /// contact or penetrating; +infinity if there are none.
  double clearance_static_m = 0.0;
  /// Surface-to-surface distance from the footprint to the nearest person [m] (0 in contact).
  double clearance_people_m = 0.0;
  bool collision_static = false;  ///< the footprint overlaps a static obstacle
  bool collision_people = false;  ///< the footprint overlaps a person
};

/// A component that reads ground truth: the only way truth reaches an algorithm-side component, and
/// only components registered under an `oracle_*` name may implement it (the pipeline checks). The
/// pipeline calls setTruth with the state at the end of each source step, before the component runs.
class TruthInput {
 public:
  virtual ~TruthInput() = default;
  /// The true state at the end of the latest source step.
  virtual void setTruth(const GroundTruth& truth) = 0;
};

/// Sets every truth-only field of `frame` to "unknown" (Detection2D::truth_id = -1,
/// LidarPoint::hit_id = -1): what a frame looks like to an algorithm.
void scrubTruth(SensorFrame& frame);

/// A source of sensor data: the closed-loop simulator or an open-loop recorded episode. It advances
/// in fixed steps of simulated time; each step applies the command (closed loop only) and returns
/// the messages delivered during the step.
class Source {
 public:
  virtual ~Source() = default;
  /// The robot and its sensors (valid for the lifetime of the source).
  virtual const SensorSuite& sensors() const = 0;
  /// Length of one step [ns].
  virtual TimeNs stepNs() const = 0;
  /// Current time: the end of the last step (the start time before the first step).
  virtual TimeNs now() const = 0;
  /// True once the episode's duration (or the recording) is exhausted; step() then throws.
  virtual bool done() const = 0;
  /// True if commands move the robot (simulator); false if they are ignored (recordings).
  virtual bool closedLoop() const = 0;
  /// True if step() can fill a GroundTruth.
  virtual bool hasGroundTruth() const = 0;
  /// Applies `command` for the step, advances time by stepNs(), fills `frame` (cleared first) with
  /// the messages delivered in (old now, new now] and, if `truth` is non-null and ground truth
  /// exists, the state at the new now. Throws std::logic_error if done().
  virtual void step(const VelocityCommand& command, SensorFrame& frame, GroundTruth* truth) = 0;
  /// Fills `truth` with the state now (before the next step) and returns true if the source knows it
  /// (the simulator); false otherwise (the default, e.g. a recording before its first step). Lets the
  /// oracles of a closed loop see the initial state before the first command.
  virtual bool currentTruth(GroundTruth& truth);
};

}  // namespace leash

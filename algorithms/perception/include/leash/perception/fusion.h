#pragma once
/// @file fusion.h
/// The paper's sensor fusion ("Sensor Fusion"): each camera's person boxes are compared with the AoA
/// bearing, the box within the gate closest to it is accepted, the box is projected into the LiDAR
/// scan (its frustum), large planes are removed by RANSAC and the first large mass the box intersects
/// (Euclidean clustering) is the leader hypothesis: its ground position and its 3D points.
///
/// Frames (core/messages.h): R the base, O odometry, L the LiDAR, C a camera's optical frame (x right,
/// y down, z forward). Bearings are radians, counter-clockwise from +x_R.

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "leash/core/messages.h"
#include "leash/core/params.h"
#include "leash/core/pose.h"
#include "leash/perception/cloud_ops.h"

namespace leash::perception {

/// The horizontal bearings of a box seen from its camera, in R [rad].
struct BoxBearing {
  double centre_rad = 0.0;  ///< bearing of the box's horizontal centre (column (u_min + u_max) / 2)
  double left_rad = 0.0;    ///< bearing of its left edge (u_min): the larger bearing
  double right_rad = 0.0;   ///< bearing of its right edge (u_max)
};

/// The bearings of `box` (pixels of `camera`'s image) through the camera's intrinsics and mount
/// X_RC, at the principal row cy. Seen from the camera's optical centre, not the base origin.
BoxBearing boxBearing(const Detection2D& box, const CameraInfo& camera);

/// True if the box is usable: finite coordinates, u_min < u_max, v_min < v_max, person class.
bool validBox(const Detection2D& box);

/// Angle from `bearing_rad` to the interval [right_rad, left_rad] of `b` [rad] (0 inside it).
double angleToBox(const BoxBearing& b, double bearing_rad);

/// One box chosen among the detection frames.
struct BoxChoice {
  std::size_t frame = 0;       ///< index into the detection frames given
  std::size_t detection = 0;   ///< index into that frame's detections
  double offset_rad = 0.0;     ///< |bearing - box centre bearing| [rad]
};

/// The paper's gate: among the valid person boxes with score >= min_score of `frames` (cameras of
/// `suite`; frames of cameras the suite does not have are skipped), those whose bearing interval is
/// within `gate_rad` of `bearing_R` [rad, frame R], the one whose centre bearing is closest to it.
/// nullopt if none is within the gate.
std::optional<BoxChoice> selectBoxByBearing(const std::vector<DetectionFrame>& frames, const SensorSuite& suite,
                                            double bearing_R, double gate_rad, double min_score);

/// How the box becomes a leader hypothesis in the LiDAR scan.
struct HypothesisParams {
  double ground_band_m = 0.1;         ///< frustum points lower than this above z = 0 (the ground under R) are dropped [m]
  PlaneParams planes;                 ///< large planes removed from the frustum's points
  double box_margin_px = 2.0;         ///< the frustum is the box grown by this on every side [px]
  double max_range_m = 12.0;          ///< frustum points farther than this from the camera are ignored [m]
  double cluster_tolerance_m = 0.2;   ///< Euclidean clustering distance [m]
  int min_cluster_points = 10;        ///< a mass needs this many points to be "large"
  double min_height_m = 0.2;          ///< a mass must reach above this height in O (not a floor remnant) [m]
  double surface_to_centre_m = 0.2;  ///< added along the line of sight: returns hit the body's front [m]

  template <class V>
  void visit(V& v) {
    v.field("ground_band_m", ground_band_m,
            "frustum points lower than this above z = 0 of O (R's origin is on the ground) are dropped before the "
            "planes [m]: the floor patch a box's frustum holds is often too small for RANSAC to call it large, and "
            "joins the feet; a negative value keeps every point",
            params::inRange(-1e4, 10));
    v.field("planes", planes, "the large planes (floor, walls) removed from the box's frustum points by RANSAC");
    v.field("box_margin_px", box_margin_px, "the frustum is the box grown by this many pixels on every side [px]",
            params::inRange(0, 1000));
    v.field("max_range_m", max_range_m, "frustum points farther than this from the camera are ignored [m]",
            params::inHalfOpenRange(0, 200));
    v.field("cluster_tolerance_m", cluster_tolerance_m,
            "Euclidean clustering: points closer than this belong to one mass [m]; 0.2 m joins a body's rings "
            "(2 deg apart: 10 cm at 3 m) and keeps people 0.5 m apart separate",
            params::inHalfOpenRange(0, 5));
    v.field("min_cluster_points", min_cluster_points, "a mass needs at least this many points to be the leader",
            params::inRange(1, 100000));
    v.field("min_height_m", min_height_m, "a mass must have a point higher than this above the ground [m]",
            params::inRange(-10, 10));
    v.field("surface_to_centre_m", surface_to_centre_m,
            "the hypothesis' centre is the mass's x-y centroid moved this far away from the LiDAR, since the "
            "returns lie on the body's front (their centroid is about r pi / 4 from the axis of a cylinder of radius r seen at even azimuth steps: 0.2 m for r = 0.25 m) [m]",
            params::inRange(0, 2));
  }
  void validate() const { params::checkFields(*this); }
};

/// A leader hypothesis: where the leader stands and its points.
struct LeaderHypothesis {
  TimeNs t_ns = 0;                                  ///< the scan's time
  Eigen::Vector2d p_O = Eigen::Vector2d::Zero();    ///< ground position of the body's centre in O [m]
  Cloud points_O;                                   ///< the mass's LiDAR points in O [m]
  double range_m = 0.0;                             ///< median distance of the mass from the camera [m]
};

/// The scan's valid, finite points in O: p_O = X_OL * p_L. Points of L with a non-finite coordinate
/// or `valid == false` are skipped.
Cloud scanInFrame(const LidarScan& scan, const Pose3& X_OL);

/// Indices of the points of `cloud_O` inside the frustum of `box` (grown by `margin_px`) of a camera
/// at pose X_OC with `intrinsics`: in front of the camera (z_C > 0), no farther than `max_range_m`,
/// projecting into the box.
std::vector<int> frustumIndices(const Cloud& cloud_O, const Pose3& X_OC, const CameraIntrinsics& intrinsics,
                                const Detection2D& box, double margin_px, double max_range_m);

/// The leader hypothesis of `box`: the frustum's points of `cloud_O` (a scan in O at time `t_ns`,
/// LiDAR origin `lidar_O` in O) above the ground band, large planes removed, clustered; the mass nearest to the camera
/// (median distance) with min_cluster_points and a point above min_height_m. nullopt if none.
std::optional<LeaderHypothesis> hypothesisFromBox(const Cloud& cloud_O, TimeNs t_ns, const Eigen::Vector3d& lidar_O,
                                                  const Pose3& X_OC, const CameraIntrinsics& intrinsics,
                                                  const Detection2D& box, const HypothesisParams& params);

/// Every mass of the box's frustum that qualifies (min_cluster_points, a point above min_height_m),
/// nearest to the camera first; hypothesisFromBox is the first of them. For re-acquiring an occluded
/// track, where the first mass may be the occluder.
std::vector<LeaderHypothesis> hypothesesFromBox(const Cloud& cloud_O, TimeNs t_ns, const Eigen::Vector3d& lidar_O,
                                                const Pose3& X_OC, const CameraIntrinsics& intrinsics,
                                                const Detection2D& box, const HypothesisParams& params);

/// The hypothesis' centre from its points: x-y centroid moved `surface_to_centre_m` away from the
/// LiDAR origin `lidar_O` along the line of sight.
Eigen::Vector2d bodyCentre(const Cloud& points, const std::vector<int>& indices, const Eigen::Vector3d& lidar_O,
                           double surface_to_centre_m);

}  // namespace leash::perception

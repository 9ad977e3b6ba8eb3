#pragma once
/// @file ros1_import.h
/// Import of a ROS1 bag (sensor_msgs/LaserScan or sensor_msgs/PointCloud2, nav_msgs/Odometry) into a
/// recorded-episode folder (EPISODE_FORMAT.md, "Imported ROS1 bags"), which RecordedEpisode then
/// replays open loop. The bag is read with `Ros1Bag` (ros1_bag.h); no ground truth is written.

#include <cstdint>
#include <string>

#include "leash/core/params.h"
#include "leash/core/pose.h"
#include "leash/core/time.h"

namespace leash::recorded {

/// What to import from a bag and how to lay it on the episode's step grid. Topic fields: "" = auto
/// (the bag's only topic of that type, none if it has none; several of that type is an error),
/// "none" = do not import, anything else = that topic (it must exist with the right type).
struct Ros1ImportOptions {
  std::string laser_scan_topic;    ///< sensor_msgs/LaserScan topic, "" auto, "none" skip
  std::string point_cloud_topic;   ///< sensor_msgs/PointCloud2 topic, "" auto, "none" skip
  std::string odometry_topic;      ///< nav_msgs/Odometry topic, "" auto, "none" skip
  std::int64_t step_ns = 10'000'000;  ///< episode step [ns]
  PoseParams lidar_mount;          ///< the LiDAR (scan / cloud frame) in the robot frame: X_RL
  std::string name;                ///< episode name; "" = the bag file's name without .bag
  double start_s = 0.0;            ///< import only messages at least this long after the earliest stamp [s]
  double duration_s = 0.0;         ///< ... and less than start_s + this after it [s]; 0 = to the end

  template <class V>
  void visit(V& v) {
    v.field("laser_scan_topic", laser_scan_topic,
            "sensor_msgs/LaserScan topic to import; empty = the bag's only LaserScan topic (if any), 'none' = skip");
    v.field("point_cloud_topic", point_cloud_topic,
            "sensor_msgs/PointCloud2 topic to import; empty = the bag's only PointCloud2 topic (if any), 'none' = "
            "skip; a bag with both a scan and a cloud topic needs one of them set to 'none'");
    v.field("odometry_topic", odometry_topic,
            "nav_msgs/Odometry topic to import; empty = the bag's only Odometry topic (if any), 'none' = skip");
    v.field("step_ns", step_ns,
            "episode step [ns]; a message stamped t after the first message is delivered in the step ending at or "
            "after t", params::inRange(1e3, 1e10));
    v.field("lidar_mount", lidar_mount, "pose of the LiDAR frame (the scan's / cloud's frame_id) in the robot frame");
    v.field("name", name, "episode name written to episode.json; empty = the bag file name without '.bag'");
    v.field("start_s", start_s,
            "a slice of the bag: only messages stamped at least this long after the earliest stamp of the selected "
            "topics are imported, and the earliest kept stamp becomes t = 0 [s]",
            params::inRange(0, 1e7));
    v.field("duration_s", duration_s,
            "the slice's length: messages stamped start_s + duration_s or later after the earliest stamp are left out "
            "[s]; 0 = to the end of the bag",
            params::inRange(0, 1e7));
  }
  void validate() const { params::checkFields(*this); }
};

/// Imports `bag_path` into the episode folder `out_dir` (EpisodeWriter's overwrite rules apply).
/// Time origin: the earliest header stamp among the imported messages becomes t = 0 (start_ns = 0).
/// LaserScan -> a 1-ring LidarScan per message, one firing per beam with its own azimuth, invalid
/// beams kept as invalid; PointCloud2 -> a LidarScan per message (rings = rows of an organized
/// cloud); Odometry -> Odometry (yaw from the quaternion). The SensorSuite has the LiDAR (model
/// derived from the first message, see EPISODE_FORMAT.md) and the odometry rate; no cameras, no AoA.
/// @throws ParamError for invalid options; InputError "BAG: ..." for a bag that cannot be read (see
///   Ros1Bag; a build without ROS1 support says so), a requested topic that is missing or of another
///   type, an ambiguous auto-detection ("BAG: several sensor_msgs/LaserScan topics (/a, /b); set
///   laser_scan_topic"), both a LaserScan and a PointCloud2 source, nothing to import, a message
///   that does not fit a scan (no beams; a LaserScan angle or range limit that is not finite, "BAG: topic
///   T message N: angle_increment is nan, expected a finite angle of at most 2 pi rad in magnitude");
///   InputError from EpisodeWriter for the output folder.
void importRos1Bag(const std::string& bag_path, const Ros1ImportOptions& options, const std::string& out_dir);

}  // namespace leash::recorded

#pragma once
/// @file ros1_bag.h
/// Reader of ROS1 bag files (format 2.0, uncompressed, bz2 or lz4 chunks) for the message types an
/// importer needs: sensor_msgs/LaserScan, sensor_msgs/PointCloud2 and nav_msgs/Odometry. Messages come
/// out as plain structs; no ROS header is visible here (the bag library is linked privately).
///
/// Times: `stamp_ns` is the message's header stamp, `record_time_ns` the time the recorder received
/// it; both are ROS times (nanoseconds since the Unix epoch for a real recording) as TimeNs. Frames:
/// values are in the message's own `frame_id` (an importer applies the extrinsics).
/// Errors: every problem with the file (unreadable, not a bag, truncated, corrupt chunk or index, a
/// message that does not deserialize), a missing topic and a topic of another type are InputError whose
/// message starts with the bag's path; the bag library's own exceptions never escape. Because
/// rosbag_storage trusts the offsets and lengths in the file (corrupt ones crash it), the constructor
/// first walks every record of the file and checks lengths, index entries, chunk infos and connection
/// ids (bz2 / lz4 chunks are decompressed for this, with rosbag's own libraries, and must decompress
/// to exactly their size field, at most 256 MiB); message payloads are then deserialized by this reader
/// with every length checked.

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "leash/core/time.h"

namespace leash::recorded {

/// One topic of a bag.
struct BagTopicInfo {
  std::string topic;             //!< e.g. "/scan"
  std::string type;              //!< ROS message type, e.g. "sensor_msgs/LaserScan"
  std::uint64_t message_count = 0;  //!< messages on this topic
};

/// sensor_msgs/LaserScan: ranges over angles angle_min_rad + i * angle_increment_rad, counter-clockwise
/// about the frame's z axis (ROS convention: x forward).
struct LaserScanMsg {
  TimeNs stamp_ns = 0;          //!< header stamp: acquisition time of the first beam [ns]
  TimeNs record_time_ns = 0;    //!< time the message was recorded [ns]
  std::string frame_id;         //!< frame of the scanner
  float angle_min_rad = 0.0f;   //!< angle of the first beam [rad]
  float angle_max_rad = 0.0f;   //!< angle of the last beam [rad]
  float angle_increment_rad = 0.0f;  //!< angle between beams [rad]
  float time_increment_s = 0.0f;     //!< time between beams [s]
  float scan_time_s = 0.0f;          //!< time between scans [s]
  float range_min_m = 0.0f;          //!< smallest valid range [m]
  float range_max_m = 0.0f;          //!< largest valid range [m]
  std::vector<float> ranges_m;       //!< one per beam [m]; outside [min, max] or inf/nan means no return
  std::vector<float> intensities;    //!< one per beam or empty (device units)
};

/// A point of a cloud, in the cloud's frame [m].
struct CloudPoint {
  float x_m = 0.0f;  //!< x [m]
  float y_m = 0.0f;  //!< y [m]
  float z_m = 0.0f;  //!< z [m]
};

/// sensor_msgs/PointCloud2 reduced to its x, y, z fields (FLOAT32 or FLOAT64, little endian).
struct PointCloudMsg {
  TimeNs stamp_ns = 0;        //!< header stamp [ns]
  TimeNs record_time_ns = 0;  //!< time the message was recorded [ns]
  std::string frame_id;       //!< frame of the points
  std::uint32_t width = 0;    //!< points per row
  std::uint32_t height = 0;   //!< rows (1 for an unorganized cloud)
  bool is_dense = false;      //!< the message's claim that no point is invalid
  std::vector<CloudPoint> points;  //!< height * width points, row-major, invalid (NaN) points kept
};

/// nav_msgs/Odometry: pose of child_frame_id in frame_id, twist in child_frame_id.
struct OdometryMsg {
  TimeNs stamp_ns = 0;             //!< header stamp [ns]
  TimeNs record_time_ns = 0;       //!< time the message was recorded [ns]
  std::string frame_id;            //!< frame of the pose (e.g. "odom")
  std::string child_frame_id;      //!< frame of the twist (e.g. "base_link")
  std::array<double, 3> position_m{};         //!< x, y, z [m]
  std::array<double, 4> orientation_wxyz{1.0, 0.0, 0.0, 0.0};  //!< unit quaternion w, x, y, z
  std::array<double, 3> linear_mps{};         //!< linear velocity x, y, z [m/s]
  std::array<double, 3> angular_radps{};      //!< angular velocity x, y, z [rad/s]
  std::array<double, 36> pose_covariance{};   //!< row-major 6x6 (x, y, z, rot x, rot y, rot z)
  std::array<double, 36> twist_covariance{};  //!< row-major 6x6
};

/// True if this build can read ROS1 bags (CMake option LEASH_ROS1); otherwise every Ros1Bag
/// constructor throws InputError saying so.
bool ros1BagSupported();

/// An open ROS1 bag, read-only. Not copyable; movable.
class Ros1Bag {
 public:
  /// Opens and indexes the bag.
  /// @throws InputError "PATH: cannot read ROS1 bag: REASON" for an unreadable, non-bag, truncated or
  ///   corrupt file, e.g. REASON "not a ROS1 bag 2.0: the file does not start with '#ROSBAG V2.0'",
  ///   "truncated: wanted 4 bytes at byte N of a M-byte file", "record at byte N: data length L runs past
  ///   the end of its file", or the bag library's own explanation.
  explicit Ros1Bag(const std::string& path);
  ~Ros1Bag();
  Ros1Bag(Ros1Bag&&) noexcept;
  Ros1Bag& operator=(Ros1Bag&&) noexcept;
  Ros1Bag(const Ros1Bag&) = delete;
  Ros1Bag& operator=(const Ros1Bag&) = delete;

  /// The bag's path as given.
  const std::string& path() const;
  /// Every topic with its type and message count, sorted by topic name.
  std::vector<BagTopicInfo> topics() const;

  /// All messages of `topic` in recording order.
  /// @throws InputError "PATH: no topic TOPIC in the bag (topics: A, B)" if absent;
  ///   "PATH: topic TOPIC has type T, not sensor_msgs/LaserScan" for another type;
  ///   "PATH: cannot read ROS1 bag: REASON" if a message cannot be read or deserialized (REASON e.g.
  ///   "message 7 on /scan: message is shorter than its type") or the topic's md5sum differs from the
  ///   message definition this reader knows.
  std::vector<LaserScanMsg> readLaserScans(const std::string& topic) const;
  /// As readLaserScans, for sensor_msgs/PointCloud2; additionally
  /// "PATH: topic TOPIC message N: REASON" when a cloud lacks float x/y/z fields, is big-endian, or its
  /// data is shorter than its layout says.
  std::vector<PointCloudMsg> readPointClouds(const std::string& topic) const;
  /// As readLaserScans, for nav_msgs/Odometry.
  std::vector<OdometryMsg> readOdometry(const std::string& topic) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace leash::recorded

// ROS1 bag -> recorded episode (EPISODE_FORMAT.md, "Imported ROS1 bags"). Reads through Ros1Bag, so
// a build without ROS1 support fails with Ros1Bag's InputError.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "leash/core/angles.h"
#include "leash/core/error.h"
#include "leash/core/messages.h"
#include "leash/core/params.h"
#include "leash/recorded/episode.h"
#include "leash/recorded/ros1_bag.h"
#include "leash/recorded/ros1_import.h"
#include "quote.h"

namespace leash::recorded {
namespace {

constexpr const char* kLaserScanType = "sensor_msgs/LaserScan";
constexpr const char* kPointCloudType = "sensor_msgs/PointCloud2";
constexpr const char* kOdometryType = "nav_msgs/Odometry";

std::string joinTopics(const std::vector<BagTopicInfo>& topics) {
  std::string s;
  for (const BagTopicInfo& t : topics)
    s += (s.empty() ? "" : ", ") + internal::quoteForMessage(t.topic) + " (" + internal::quoteForMessage(t.type) + ")";
  return s.empty() ? "none" : s;
}

/// The topic to import for one option: "" if none.
std::string resolveTopic(const std::string& bag_path, const std::vector<BagTopicInfo>& topics,
                         const std::string& option, const char* option_name, const char* type) {
  if (option == "none") return "";
  if (!option.empty()) return option;  // Ros1Bag checks existence and type with its own messages
  std::vector<std::string> found;
  for (const BagTopicInfo& t : topics)
    if (t.type == type) found.push_back(t.topic);
  if (found.size() <= 1) return found.empty() ? "" : found.front();
  std::string list;
  for (const std::string& t : found) list += (list.empty() ? "" : ", ") + internal::quoteForMessage(t);
  throw InputError(bag_path + ": several " + type + " topics (" + list + "); set " + option_name);
}

/// Median of the intervals between consecutive sorted times [s]; 0 with fewer than two.
double medianIntervalS(std::vector<TimeNs> t) {
  if (t.size() < 2) return 0.0;
  std::sort(t.begin(), t.end());
  std::vector<TimeNs> d;
  for (std::size_t i = 1; i < t.size(); ++i) d.push_back(t[i] - t[i - 1]);
  std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2), d.end());
  return nsToSeconds(d[d.size() / 2]);
}

double rateFromIntervals(const std::vector<TimeNs>& stamps, double fallback_hz) {
  const double dt = medianIntervalS(stamps);
  const double hz = dt > 0 ? 1.0 / dt : fallback_hz;
  return std::clamp(hz, 0.1, 100.0);
}

LidarScan scanFromLaser(const LaserScanMsg& m) {
  LidarScan s;
  s.t_ns = m.stamp_ns;
  s.num_rings = 1;
  s.azimuth_steps = static_cast<int>(m.ranges_m.size());
  s.points.resize(m.ranges_m.size());
  for (std::size_t i = 0; i < m.ranges_m.size(); ++i) {
    LidarPoint& p = s.points[i];
    p.azimuth_rad = m.angle_min_rad + static_cast<float>(i) * m.angle_increment_rad;
    p.ring = 0;
    const float r = m.ranges_m[i];
    p.valid = std::isfinite(r) && r >= m.range_min_m && r <= m.range_max_m;
    if (p.valid) {
      p.range_m = r;
      p.x = r * std::cos(p.azimuth_rad);
      p.y = r * std::sin(p.azimuth_rad);
    }
  }
  return s;
}

/// Checks the LaserScan fields the import uses: the beam angles and the valid range interval.
/// @throws InputError "BAG: topic T message N: FIELD is V, expected ..." otherwise.
void checkLaserScan(const std::string& bag_path, const std::string& topic, std::size_t index, const LaserScanMsg& m) {
  const std::string where = bag_path + ": topic " + topic + " message " + std::to_string(index) + ": ";
  auto angle = [&](const char* name, float v) {
    if (!(std::fabs(v) <= 2.0 * kPi))
      throw InputError(where + name + " is " + params::formatNumber(v) +
                       ", expected a finite angle of at most 2 pi rad in magnitude");
  };
  auto range = [&](const char* name, float v) {
    if (!std::isfinite(v))
      throw InputError(where + name + " is " + params::formatNumber(v) + ", expected a finite range [m]");
  };
  angle("angle_min", m.angle_min_rad);
  angle("angle_increment", m.angle_increment_rad);
  range("range_min", m.range_min_m);
  range("range_max", m.range_max_m);
}

LidarScan scanFromCloud(const PointCloudMsg& m) {
  LidarScan s;
  s.t_ns = m.stamp_ns;
  const bool organized = m.height > 1;
  s.num_rings = organized ? static_cast<int>(m.height) : 1;
  s.azimuth_steps = organized ? static_cast<int>(m.width) : static_cast<int>(m.points.size());
  s.points.resize(m.points.size());
  for (std::size_t a = 0; a < static_cast<std::size_t>(s.azimuth_steps); ++a)
    for (std::size_t r = 0; r < static_cast<std::size_t>(s.num_rings); ++r) {
      const CloudPoint& c = organized ? m.points[r * m.width + a] : m.points[a];
      LidarPoint& p = s.points[a * static_cast<std::size_t>(s.num_rings) + r];
      p.ring = static_cast<std::uint16_t>(r);
      // In double: a float point near FLT_MAX has a range beyond float, which makes it invalid.
      const double x = c.x_m, y = c.y_m, z = c.z_m;
      const double range = std::sqrt(x * x + y * y + z * z);
      p.valid = std::isfinite(range) && range <= std::numeric_limits<float>::max();
      if (p.valid) {
        p.x = c.x_m;
        p.y = c.y_m;
        p.z = c.z_m;
        p.range_m = static_cast<float>(range);
        p.azimuth_rad = std::atan2(c.y_m, c.x_m);
      }
    }
  return s;
}

Odometry odometryFromMsg(const OdometryMsg& m) {
  Odometry o;
  o.t_ns = m.stamp_ns;
  const auto& q = m.orientation_wxyz;  // w, x, y, z
  o.X_OR.x = m.position_m[0];
  o.X_OR.y = m.position_m[1];
  o.X_OR.yaw = std::atan2(2.0 * (q[0] * q[3] + q[1] * q[2]), 1.0 - 2.0 * (q[2] * q[2] + q[3] * q[3]));
  o.vx_mps = m.linear_mps[0];
  o.vy_mps = m.linear_mps[1];
  o.yaw_rate_radps = m.angular_radps[2];
  return o;
}

}  // namespace

void importRos1Bag(const std::string& bag_path, const Ros1ImportOptions& options, const std::string& out_dir) {
  options.validate();
  const Ros1Bag bag(bag_path);  // throws InputError, also in a build without ROS1 support
  const std::vector<BagTopicInfo> topics = bag.topics();
  const std::string scan_topic =
      resolveTopic(bag_path, topics, options.laser_scan_topic, "laser_scan_topic", kLaserScanType);
  const std::string cloud_topic =
      resolveTopic(bag_path, topics, options.point_cloud_topic, "point_cloud_topic", kPointCloudType);
  const std::string odom_topic = resolveTopic(bag_path, topics, options.odometry_topic, "odometry_topic", kOdometryType);
  if (!scan_topic.empty() && !cloud_topic.empty())
    throw InputError(bag_path + ": both a " + kLaserScanType + " topic (" + scan_topic + ") and a " + kPointCloudType +
                     " topic (" + cloud_topic + "); an episode holds one LiDAR: set laser_scan_topic or "
                     "point_cloud_topic to 'none'");
  if (scan_topic.empty() && cloud_topic.empty() && odom_topic.empty())
    throw InputError(bag_path + ": nothing to import: no " + kLaserScanType + ", " + kPointCloudType + " or " +
                     kOdometryType + " topic selected (topics: " + joinTopics(topics) + ")");

  SensorSuite suite;
  std::vector<LidarScan> scans;
  std::vector<Odometry> odometry;
  std::vector<TimeNs> scan_stamps;
  if (!scan_topic.empty()) {
    const std::vector<LaserScanMsg> msgs = bag.readLaserScans(scan_topic);
    for (std::size_t i = 0; i < msgs.size(); ++i) {
      if (msgs[i].ranges_m.empty())
        throw InputError(bag_path + ": topic " + scan_topic + " message " + std::to_string(i) + ": no beams");
      checkLaserScan(bag_path, scan_topic, i, msgs[i]);
      scans.push_back(scanFromLaser(msgs[i]));
      scan_stamps.push_back(msgs[i].stamp_ns);
    }
    if (!msgs.empty()) {
      const LaserScanMsg& m = msgs.front();
      LidarDescription& d = suite.lidar.model;
      d.num_rings = 1;
      d.min_elevation_deg = d.max_elevation_deg = 0.0;
      d.azimuth_step_deg = rad2deg(static_cast<double>(m.angle_increment_rad));
      d.rate_hz = rateFromIntervals(scan_stamps, m.scan_time_s > 0 ? 1.0 / m.scan_time_s : 10.0);
      d.min_range_m = m.range_min_m;
      d.max_range_m = m.range_max_m;
    }
  }
  if (!cloud_topic.empty()) {
    const std::vector<PointCloudMsg> msgs = bag.readPointClouds(cloud_topic);
    double max_range = 0.0;
    for (std::size_t i = 0; i < msgs.size(); ++i) {
      if (msgs[i].points.empty())
        throw InputError(bag_path + ": topic " + cloud_topic + " message " + std::to_string(i) + ": no points");
      scans.push_back(scanFromCloud(msgs[i]));
      scan_stamps.push_back(msgs[i].stamp_ns);
      for (const LidarPoint& p : scans.back().points)
        if (p.valid) max_range = std::max(max_range, static_cast<double>(p.range_m));
    }
    if (!msgs.empty()) {
      LidarDescription& d = suite.lidar.model;
      d.num_rings = scans.front().num_rings;
      d.min_elevation_deg = d.max_elevation_deg = 0.0;  // unknown: a cloud does not say
      d.azimuth_step_deg = 360.0 / scans.front().azimuth_steps;
      d.rate_hz = rateFromIntervals(scan_stamps, 10.0);
      d.min_range_m = 0.0;
      d.max_range_m = max_range > 0 ? max_range : 100.0;
    }
  }
  if (!odom_topic.empty()) {
    for (const OdometryMsg& m : bag.readOdometry(odom_topic)) odometry.push_back(odometryFromMsg(m));
    std::vector<TimeNs> stamps;
    for (const Odometry& o : odometry) stamps.push_back(o.t_ns);
    suite.odometry_rate_hz = odometry.empty() ? 0.0 : rateFromIntervals(stamps, 10.0);
  }
  suite.has_lidar = !scans.empty() || !scan_topic.empty() || !cloud_topic.empty();
  suite.lidar.X_RL = options.lidar_mount.toPose3();
  if (scans.empty() && odometry.empty())
    throw InputError(bag_path + ": nothing to import: the selected topics hold no messages");
  if (options.start_s > 0 || options.duration_s > 0) {
    TimeNs earliest = std::numeric_limits<TimeNs>::max();
    for (const LidarScan& sc : scans) earliest = std::min(earliest, sc.t_ns);
    for (const Odometry& o : odometry) earliest = std::min(earliest, o.t_ns);
    // In double, then compared: a stamp minus the earliest fits an int64, the slice bounds may not.
    auto outside = [&](TimeNs t) {
      const double dt = nsToSeconds(t - earliest);
      return dt < options.start_s || (options.duration_s > 0 && dt >= options.start_s + options.duration_s);
    };
    scans.erase(std::remove_if(scans.begin(), scans.end(), [&](const LidarScan& sc) { return outside(sc.t_ns); }),
                scans.end());
    odometry.erase(std::remove_if(odometry.begin(), odometry.end(), [&](const Odometry& o) { return outside(o.t_ns); }),
                   odometry.end());
    if (scans.empty() && odometry.empty())
      throw InputError(bag_path + ": nothing to import: no message in the slice start_s = " +
                       params::formatNumber(options.start_s) + " s, duration_s = " +
                       params::formatNumber(options.duration_s) + " s");
  }

  // Capture order, then the time origin: the earliest stamp becomes t = 0.
  std::stable_sort(scans.begin(), scans.end(), [](const LidarScan& a, const LidarScan& b) { return a.t_ns < b.t_ns; });
  std::stable_sort(odometry.begin(), odometry.end(),
                   [](const Odometry& a, const Odometry& b) { return a.t_ns < b.t_ns; });
  TimeNs origin = std::numeric_limits<TimeNs>::max();
  if (!scans.empty()) origin = std::min(origin, scans.front().t_ns);
  if (!odometry.empty()) origin = std::min(origin, odometry.front().t_ns);
  for (LidarScan& s : scans) s.t_ns -= origin;
  for (Odometry& o : odometry) o.t_ns -= origin;
  const TimeNs step_ns = options.step_ns;
  auto stepOf = [&](TimeNs t) -> std::int64_t { return t <= 0 ? 0 : (t + step_ns - 1) / step_ns - 1; };
  std::int64_t steps = 0;
  if (!scans.empty()) steps = std::max(steps, stepOf(scans.back().t_ns) + 1);
  if (!odometry.empty()) steps = std::max(steps, stepOf(odometry.back().t_ns) + 1);

  constexpr std::int64_t kMaxSteps = 100'000'000;
  if (steps > kMaxSteps)
    throw InputError(bag_path + ": the imported messages span " + std::to_string(nsToSeconds(steps * step_ns)) +
                     " s, more than " + std::to_string(kMaxSteps) + " steps of " + std::to_string(step_ns) +
                     " ns (a corrupt stamp, or choose a larger step_ns)");

  EpisodeInfo info;
  info.name = options.name.empty() ? std::filesystem::path(bag_path).stem().string() : options.name;
  info.source = "ros1 bag " + bag_path + ":";
  for (const auto& [topic, type] : {std::pair{scan_topic, kLaserScanType}, std::pair{cloud_topic, kPointCloudType},
                                    std::pair{odom_topic, kOdometryType}})
    if (!topic.empty()) info.source += " " + topic + " (" + type + ")";
  info.seed = 0;
  info.step_ns = step_ns;
  info.start_ns = 0;

  EpisodeWriter writer(out_dir, suite, info);
  SensorFrame frame;
  std::size_t next_scan = 0, next_odo = 0;
  for (std::int64_t k = 0; k < steps; ++k) {
    frame.clear();
    frame.t_ns = (k + 1) * step_ns;
    while (next_odo < odometry.size() && stepOf(odometry[next_odo].t_ns) == k)
      frame.odometry.push_back(odometry[next_odo++]);
    while (next_scan < scans.size() && stepOf(scans[next_scan].t_ns) == k)
      frame.lidar.push_back(std::move(scans[next_scan++]));
    writer.write({}, frame, nullptr);
  }
  writer.finish();
}

}  // namespace leash::recorded

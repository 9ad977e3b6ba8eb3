// ROS1 bag reader on Debian's rosbag_storage (see ros1_bag.h). Every exception of the bag library is
// caught here and becomes an InputError naming the file.
#include "leash/recorded/ros1_bag.h"

#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/LaserScan.h>
#include <sensor_msgs/PointCloud2.h>
#include <sensor_msgs/PointField.h>

#include <algorithm>
#include <cstring>
#include <map>
#include <utility>

#include "leash/core/error.h"

namespace leash::recorded {

bool ros1BagSupported() { return true; }

struct Ros1Bag::Impl {
  std::string path;
  rosbag::Bag bag;
};

namespace {

std::string cannotRead(const std::string& path, const std::string& reason) {
  return path + ": cannot read ROS1 bag: " + reason;
}

TimeNs toNs(const ros::Time& t) { return static_cast<TimeNs>(t.toNSec()); }

/// Checks that `topic` exists with type `type`, then calls `fn(instance_ptr, index, record_time)` per
/// message, translating the bag library's exceptions.
template <class Msg, class Fn>
void forEachMessage(const std::string& path, rosbag::Bag& bag, const std::string& topic,
                    const std::string& type, Fn&& fn) {
  try {
    rosbag::View all(bag);
    std::vector<std::string> names;
    std::string found_type;
    for (const rosbag::ConnectionInfo* c : all.getConnections()) {
      names.push_back(c->topic);
      if (c->topic == topic) found_type = c->datatype;
    }
    if (std::find(names.begin(), names.end(), topic) == names.end()) {
      std::sort(names.begin(), names.end());
      names.erase(std::unique(names.begin(), names.end()), names.end());
      std::string list;
      for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
      throw InputError(path + ": no topic " + topic + " in the bag (topics: " +
                       (list.empty() ? "none" : list) + ")");
    }
    if (found_type != type)
      throw InputError(path + ": topic " + topic + " has type " + found_type + ", not " + type);
    rosbag::View view(bag, rosbag::TopicQuery(topic));
    std::size_t index = 0;
    for (const rosbag::MessageInstance& m : view) {
      const auto msg = m.instantiate<Msg>();
      if (!msg)
        throw InputError(cannotRead(path, "message " + std::to_string(index) + " on " + topic +
                                              " does not match " + type + " (md5sum " + m.getMD5Sum() +
                                              ")"));
      fn(*msg, index, toNs(m.getTime()));
      ++index;
    }
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw InputError(cannotRead(path, e.what()));
  }
}

/// Byte offset and size (4 or 8) of float field `name`; throws a reason string if absent or unusable.
std::pair<std::uint32_t, int> floatField(const sensor_msgs::PointCloud2& cloud, const char* name) {
  for (const auto& f : cloud.fields) {
    if (f.name != name) continue;
    if (f.datatype == sensor_msgs::PointField::FLOAT32) return {f.offset, 4};
    if (f.datatype == sensor_msgs::PointField::FLOAT64) return {f.offset, 8};
    throw std::string("field ") + name + " has datatype " + std::to_string(f.datatype) +
        ", expected FLOAT32 (7) or FLOAT64 (8)";
  }
  throw std::string("no field ") + name;
}

float readFloat(const std::uint8_t* p, int size) {
  if (size == 4) {
    float f;
    std::memcpy(&f, p, sizeof f);
    return f;
  }
  double d;
  std::memcpy(&d, p, sizeof d);
  return static_cast<float>(d);
}

}  // namespace

Ros1Bag::Ros1Bag(const std::string& path) : impl_(std::make_unique<Impl>()) {
  impl_->path = path;
  try {
    impl_->bag.open(path, rosbag::bagmode::Read);
  } catch (const std::exception& e) {
    throw InputError(cannotRead(path, e.what()));
  }
}

Ros1Bag::~Ros1Bag() = default;
Ros1Bag::Ros1Bag(Ros1Bag&&) noexcept = default;
Ros1Bag& Ros1Bag::operator=(Ros1Bag&&) noexcept = default;

const std::string& Ros1Bag::path() const { return impl_->path; }

std::vector<BagTopicInfo> Ros1Bag::topics() const {
  try {
    rosbag::View all(impl_->bag);
    std::map<std::string, BagTopicInfo> by_topic;
    for (const rosbag::ConnectionInfo* c : all.getConnections()) {
      BagTopicInfo& info = by_topic[c->topic];
      info.topic = c->topic;
      info.type = c->datatype;
    }
    for (auto& [topic, info] : by_topic)
      info.message_count = rosbag::View(impl_->bag, rosbag::TopicQuery(topic)).size();
    std::vector<BagTopicInfo> out;
    for (auto& [topic, info] : by_topic) out.push_back(std::move(info));
    return out;
  } catch (const std::exception& e) {
    throw InputError(cannotRead(impl_->path, e.what()));
  }
}

std::vector<LaserScanMsg> Ros1Bag::readLaserScans(const std::string& topic) const {
  std::vector<LaserScanMsg> out;
  forEachMessage<sensor_msgs::LaserScan>(
      impl_->path, impl_->bag, topic, "sensor_msgs/LaserScan",
      [&](const sensor_msgs::LaserScan& m, std::size_t, TimeNs record_ns) {
        LaserScanMsg s;
        s.stamp_ns = toNs(m.header.stamp);
        s.record_time_ns = record_ns;
        s.frame_id = m.header.frame_id;
        s.angle_min_rad = m.angle_min;
        s.angle_max_rad = m.angle_max;
        s.angle_increment_rad = m.angle_increment;
        s.time_increment_s = m.time_increment;
        s.scan_time_s = m.scan_time;
        s.range_min_m = m.range_min;
        s.range_max_m = m.range_max;
        s.ranges_m.assign(m.ranges.begin(), m.ranges.end());
        s.intensities.assign(m.intensities.begin(), m.intensities.end());
        out.push_back(std::move(s));
      });
  return out;
}

std::vector<PointCloudMsg> Ros1Bag::readPointClouds(const std::string& topic) const {
  std::vector<PointCloudMsg> out;
  const std::string& path = impl_->path;
  forEachMessage<sensor_msgs::PointCloud2>(
      path, impl_->bag, topic, "sensor_msgs/PointCloud2",
      [&](const sensor_msgs::PointCloud2& m, std::size_t index, TimeNs record_ns) {
        const std::string where = path + ": topic " + topic + " message " + std::to_string(index) + ": ";
        PointCloudMsg c;
        c.stamp_ns = toNs(m.header.stamp);
        c.record_time_ns = record_ns;
        c.frame_id = m.header.frame_id;
        c.width = m.width;
        c.height = m.height;
        c.is_dense = m.is_dense;
        std::pair<std::uint32_t, int> fx, fy, fz;
        try {
          fx = floatField(m, "x");
          fy = floatField(m, "y");
          fz = floatField(m, "z");
        } catch (const std::string& reason) {
          throw InputError(where + reason);
        }
        if (m.is_bigendian) throw InputError(where + "big-endian clouds are not supported");
        const std::uint64_t need_point =
            std::max({fx.first + fx.second, fy.first + fy.second, fz.first + fz.second});
        if (m.point_step < need_point)
          throw InputError(where + "point_step " + std::to_string(m.point_step) +
                           " is smaller than the x/y/z fields need (" + std::to_string(need_point) + ")");
        const std::uint64_t row_bytes = std::uint64_t{m.width} * m.point_step;
        if (m.row_step < row_bytes)
          throw InputError(where + "row_step " + std::to_string(m.row_step) + " is smaller than width * point_step (" +
                           std::to_string(row_bytes) + ")");
        const std::uint64_t need_data = std::uint64_t{m.height} * m.row_step;
        if (m.data.size() < need_data)
          throw InputError(where + "data has " + std::to_string(m.data.size()) + " bytes, height * row_step is " +
                           std::to_string(need_data));
        c.points.reserve(std::uint64_t{m.width} * m.height);
        for (std::uint32_t r = 0; r < m.height; ++r)
          for (std::uint32_t k = 0; k < m.width; ++k) {
            const std::uint8_t* p = m.data.data() + std::uint64_t{r} * m.row_step + std::uint64_t{k} * m.point_step;
            c.points.push_back({readFloat(p + fx.first, fx.second), readFloat(p + fy.first, fy.second),
                                readFloat(p + fz.first, fz.second)});
          }
        out.push_back(std::move(c));
      });
  return out;
}

std::vector<OdometryMsg> Ros1Bag::readOdometry(const std::string& topic) const {
  std::vector<OdometryMsg> out;
  forEachMessage<nav_msgs::Odometry>(
      impl_->path, impl_->bag, topic, "nav_msgs/Odometry",
      [&](const nav_msgs::Odometry& m, std::size_t, TimeNs record_ns) {
        OdometryMsg o;
        o.stamp_ns = toNs(m.header.stamp);
        o.record_time_ns = record_ns;
        o.frame_id = m.header.frame_id;
        o.child_frame_id = m.child_frame_id;
        const auto& p = m.pose.pose;
        o.position_m = {p.position.x, p.position.y, p.position.z};
        o.orientation_wxyz = {p.orientation.w, p.orientation.x, p.orientation.y, p.orientation.z};
        const auto& t = m.twist.twist;
        o.linear_mps = {t.linear.x, t.linear.y, t.linear.z};
        o.angular_radps = {t.angular.x, t.angular.y, t.angular.z};
        std::copy(m.pose.covariance.begin(), m.pose.covariance.end(), o.pose_covariance.begin());
        std::copy(m.twist.covariance.begin(), m.twist.covariance.end(), o.twist_covariance.begin());
        out.push_back(std::move(o));
      });
  return out;
}

}  // namespace leash::recorded

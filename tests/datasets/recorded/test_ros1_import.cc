// ROS1 bag -> episode import: the real laser bag of ../shared/datasets/ros1_laser_people (skipped when
// absent) imported scan for scan and replayed in order, PointCloud2 / Odometry through a bag this
// test writes, and the importer's errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "leash/core/error.h"
#include "leash/recorded/episode.h"
#include "leash/recorded/ros1_bag.h"
#include "leash/recorded/ros1_import.h"

#ifdef LEASH_TEST_WRITE_BAGS
#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <sensor_msgs/LaserScan.h>
#include <sensor_msgs/PointCloud2.h>
#include <sensor_msgs/PointField.h>
#endif

namespace leash::recorded {
namespace {

namespace fs = std::filesystem;

const std::string kBag =
    std::string(LEASH_SHARED_DIR) + "/datasets/ros1_laser_people/demo_stationary_simple_environment.bag";

class Ros1ImportTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / (std::string("leash_ros1_import_") + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string out() const { return (dir_ / "episode").string(); }
  fs::path dir_;
};

std::string importError(const std::string& bag, const Ros1ImportOptions& options, const std::string& out) {
  try {
    importRos1Bag(bag, options, out);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST_F(Ros1ImportTest, RealLaserBagImportsEveryScanAndReplaysItInOrder) {
  if (!ros1BagSupported()) GTEST_SKIP() << "this build has no ROS1 bag support (LEASH_ROS1=OFF)";
  if (!fs::exists(kBag)) GTEST_SKIP() << "ROS1 laser bag " << kBag << " is absent (a fresh clone has no ../shared)";
  Ros1ImportOptions options;
  options.lidar_mount.z_m = 0.3;
  options.lidar_mount.yaw_deg = 90.0;
  importRos1Bag(kBag, options, out());

  const std::vector<LaserScanMsg> msgs = Ros1Bag(kBag).readLaserScans("/scan");
  ASSERT_EQ(msgs.size(), 1265u);
  RecordedEpisode ep(out());
  EXPECT_FALSE(ep.hasGroundTruth());
  EXPECT_FALSE(ep.closedLoop());
  EXPECT_EQ(ep.info().name, "demo_stationary_simple_environment");
  EXPECT_EQ(ep.info().source, "ros1 bag " + kBag + ": /scan (sensor_msgs/LaserScan)");
  EXPECT_EQ(ep.stepNs(), options.step_ns);
  const SensorSuite& s = ep.sensors();
  EXPECT_TRUE(s.has_lidar);
  EXPECT_EQ(s.lidar.model.num_rings, 1);
  EXPECT_NEAR(s.lidar.model.rate_hz, 10.0, 0.1);
  EXPECT_FLOAT_EQ(static_cast<float>(s.lidar.model.max_range_m), msgs[0].range_max_m);
  EXPECT_NEAR(s.lidar.X_RL.p.z(), 0.3, 1e-15);
  EXPECT_NEAR(s.lidar.X_RL.R(1, 0), 1.0, 1e-12);  // x_L points along y_R
  EXPECT_EQ(s.odometry_rate_hz, 0.0);
  EXPECT_TRUE(s.cameras.empty());
  EXPECT_FALSE(s.has_aoa);

  // Stamps are in recording order in this bag; the importer orders by stamp.
  TimeNs origin = msgs[0].stamp_ns;
  for (const LaserScanMsg& m : msgs) origin = std::min(origin, m.stamp_ns);
  std::size_t next = 0;
  std::size_t valid = 0, beams = 0;
  SensorFrame frame;
  TimeNs last_t = -1;
  while (!ep.done()) {
    ep.step({}, frame, nullptr);
    EXPECT_TRUE(frame.odometry.empty());
    for (const LidarScan& scan : frame.lidar) {
      ASSERT_LT(next, msgs.size());
      const LaserScanMsg& m = msgs[next++];
      EXPECT_EQ(scan.t_ns, m.stamp_ns - origin);
      EXPECT_GE(scan.t_ns, last_t);  // in order
      last_t = scan.t_ns;
      // Delivered in the step whose end is the first at or after the scan's time.
      EXPECT_GE(frame.t_ns, scan.t_ns);
      if (scan.t_ns > 0) {
        EXPECT_LT(frame.t_ns - ep.stepNs(), scan.t_ns);
      }
      EXPECT_EQ(scan.num_rings, 1);
      ASSERT_EQ(scan.azimuth_steps, static_cast<int>(m.ranges_m.size()));
      ASSERT_EQ(scan.points.size(), m.ranges_m.size());
      for (std::size_t i = 0; i < m.ranges_m.size(); ++i) {
        const LidarPoint& p = scan.points[i];
        const float r = m.ranges_m[i];
        const bool in_limits = std::isfinite(r) && r >= m.range_min_m && r <= m.range_max_m;
        ASSERT_EQ(p.valid, in_limits) << "scan " << next - 1 << " beam " << i;
        EXPECT_EQ(p.azimuth_rad, m.angle_min_rad + static_cast<float>(i) * m.angle_increment_rad);
        EXPECT_EQ(p.ring, 0);
        if (in_limits) {
          EXPECT_EQ(p.range_m, r);  // exactly the bag's range
          EXPECT_NEAR(std::hypot(p.x, p.y), r, 1e-5f * r);
          EXPECT_EQ(p.z, 0.0f);
          ++valid;
        } else {
          EXPECT_EQ(p.range_m, 0.0f);
        }
        ++beams;
      }
    }
  }
  EXPECT_EQ(next, msgs.size());
  // The bag's documented share of returns within limits (datasets/recorded/README.md): 33.5%.
  EXPECT_NEAR(static_cast<double>(valid) / static_cast<double>(beams), 0.335, 0.005);
  std::printf("imported %zu scans, %zu beams, %zu valid, %lld steps\n", msgs.size(), beams, valid,
              static_cast<long long>(ep.numSteps()));
}

// A slice of the real bag: the scans stamped 10 s to 15 s after the first, the first kept one at t = 0.
TEST_F(Ros1ImportTest, ASliceOfTheRealBagKeepsItsScansFromTimeZero) {
  if (!ros1BagSupported()) GTEST_SKIP() << "this build has no ROS1 bag support (LEASH_ROS1=OFF)";
  if (!fs::exists(kBag)) GTEST_SKIP() << "ROS1 laser bag " << kBag << " is absent (a fresh clone has no ../shared)";
  const std::vector<LaserScanMsg> msgs = Ros1Bag(kBag).readLaserScans("/scan");
  TimeNs origin = msgs[0].stamp_ns;
  for (const LaserScanMsg& m : msgs) origin = std::min(origin, m.stamp_ns);
  std::vector<TimeNs> kept;
  for (const LaserScanMsg& m : msgs)
    if (m.stamp_ns - origin >= 10'000'000'000LL && m.stamp_ns - origin < 15'000'000'000LL) kept.push_back(m.stamp_ns);
  std::sort(kept.begin(), kept.end());
  ASSERT_GT(kept.size(), 45u);
  Ros1ImportOptions options;
  options.start_s = 10.0;
  options.duration_s = 5.0;
  importRos1Bag(kBag, options, out());
  RecordedEpisode ep(out());
  SensorFrame frame;
  std::vector<TimeNs> got;
  while (!ep.done()) {
    ep.step({}, frame, nullptr);
    for (const LidarScan& scan : frame.lidar) got.push_back(scan.t_ns + kept.front());
  }
  EXPECT_EQ(got, kept);
  options.start_s = 200.0;  // the bag is 126 s long
  EXPECT_EQ(importError(kBag, options, out()),
            kBag + ": nothing to import: no message in the slice start_s = 200 s, duration_s = 5 s");
}

TEST_F(Ros1ImportTest, ErrorsNameTheBagAndTheProblem) {
  Ros1ImportOptions options;
  const std::string missing = (dir_ / "missing.bag").string();
  const std::string e = importError(missing, options, out());
  EXPECT_EQ(e.rfind(missing + ": cannot read ROS1 bag: ", 0), 0u) << e;
  EXPECT_FALSE(fs::exists(fs::path(out()) / "episode.json"));

  options.step_ns = 0;
  EXPECT_THROW(importRos1Bag(missing, options, out()), ParamError);

  if (!ros1BagSupported() || !fs::exists(kBag)) return;
  Ros1ImportOptions none;
  none.laser_scan_topic = "none";
  EXPECT_EQ(importError(kBag, none, out()),
            kBag + ": nothing to import: no sensor_msgs/LaserScan, sensor_msgs/PointCloud2 or nav_msgs/Odometry topic "
                   "selected (topics: /scan (sensor_msgs/LaserScan))");
  Ros1ImportOptions wrong;
  wrong.odometry_topic = "/scan";
  EXPECT_EQ(importError(kBag, wrong, out()), kBag + ": topic /scan has type sensor_msgs/LaserScan, not nav_msgs/Odometry");
  Ros1ImportOptions absent;
  absent.laser_scan_topic = "/laser";
  EXPECT_EQ(importError(kBag, absent, out()), kBag + ": no topic /laser in the bag (topics: /scan)");
}

#ifdef LEASH_TEST_WRITE_BAGS
/// A bag with an organized 2 x 3 PointCloud2 (one NaN point), Odometry, and optionally extra topics.
void writeBag(const std::string& path, bool extra_laser_topics) {
  rosbag::Bag bag;
  bag.open(path, rosbag::bagmode::Write);
  for (int k = 0; k < 3; ++k) {
    const std::uint64_t t = 5'000'000'000ULL + 100'000'000ULL * static_cast<unsigned>(k);
    sensor_msgs::PointCloud2 c;
    c.header.stamp.fromNSec(t + 1'000'000);
    c.header.frame_id = "velodyne";
    c.height = 2;
    c.width = 3;
    const char* names[] = {"x", "y", "z"};
    for (int f = 0; f < 3; ++f) {
      sensor_msgs::PointField pf;
      pf.name = names[f];
      pf.offset = static_cast<std::uint32_t>(4 * f);
      pf.datatype = sensor_msgs::PointField::FLOAT32;
      pf.count = 1;
      c.fields.push_back(pf);
    }
    c.point_step = 12;
    c.row_step = c.point_step * c.width;
    c.is_dense = false;
    c.data.assign(c.row_step * c.height, 0);
    for (std::uint32_t i = 0; i < 6; ++i) {
      const float v[3] = {1.0f + static_cast<float>(i), static_cast<float>(k) - static_cast<float>(i), 0.5f};
      std::memcpy(c.data.data() + i * c.point_step, v, sizeof v);
    }
    const float nan = std::nanf("");
    std::memcpy(c.data.data() + 4 * c.point_step, &nan, 4);  // row 1, column 1
    bag.write("/points", c.header.stamp, c);
    nav_msgs::Odometry o;
    o.header.stamp.fromNSec(t);
    o.pose.pose.position.x = 1.0 + k;
    o.pose.pose.position.y = -2.0;
    o.pose.pose.orientation.w = std::cos(0.25);
    o.pose.pose.orientation.z = std::sin(0.25);
    o.twist.twist.linear.x = 0.7;
    o.twist.twist.linear.y = 0.1;
    o.twist.twist.angular.z = -0.3;
    bag.write("/odom", o.header.stamp, o);
    if (extra_laser_topics) {
      sensor_msgs::LaserScan s;
      s.header.stamp.fromNSec(t);
      s.ranges = {1.0f, 2.0f};
      bag.write("/scan_a", s.header.stamp, s);
      bag.write("/scan_b", s.header.stamp, s);
    }
  }
  bag.close();
}

/// A bag with one LaserScan topic /scan of two 4-beam messages; `edit` changes the first message.
template <class Edit>
void writeLaserBag(const std::string& path, Edit&& edit) {
  rosbag::Bag bag;
  bag.open(path, rosbag::bagmode::Write);
  for (int k = 0; k < 2; ++k) {
    sensor_msgs::LaserScan s;
    s.header.stamp.fromNSec(2'000'000'000ULL + 100'000'000ULL * static_cast<unsigned>(k));
    s.header.frame_id = "laser";
    s.angle_min = -1.0f;
    s.angle_increment = 0.5f;
    s.angle_max = 0.5f;
    s.range_min = 0.1f;
    s.range_max = 5.0f;
    s.ranges = {1.0f, 2.0f, 3.0f, 4.0f};
    if (k == 0) edit(s);
    bag.write("/scan", s.header.stamp, s);
  }
  bag.close();
}

// A well-formed bag whose LaserScan has a non-finite angle or range limit is bad input (it ended in
// "internal error: EpisodeWriter: ... is not finite"; reproducers scan_nan_increment.bag,
// scan_inf_rangemax.bag).
TEST_F(Ros1ImportTest, NonFiniteLaserScanFieldsAreBadInput) {
  if (!ros1BagSupported()) GTEST_SKIP() << "this build has no ROS1 bag support (LEASH_ROS1=OFF)";
  const std::string bag = (dir_ / "scan.bag").string();
  const float nan = std::nanf(""), inf = std::numeric_limits<float>::infinity();
  writeLaserBag(bag, [&](sensor_msgs::LaserScan& s) { s.angle_increment = nan; });
  EXPECT_EQ(importError(bag, {}, out()),
            bag + ": topic /scan message 0: angle_increment is nan, expected a finite angle of at most 2 pi rad in "
                  "magnitude");
  writeLaserBag(bag, [&](sensor_msgs::LaserScan& s) { s.angle_min = 7.0f; });
  EXPECT_EQ(importError(bag, {}, out()),
            bag + ": topic /scan message 0: angle_min is 7, expected a finite angle of at most 2 pi rad in magnitude");
  writeLaserBag(bag, [&](sensor_msgs::LaserScan& s) { s.range_max = inf; });
  EXPECT_EQ(importError(bag, {}, out()), bag + ": topic /scan message 0: range_max is inf, expected a finite range [m]");
  writeLaserBag(bag, [&](sensor_msgs::LaserScan& s) { s.range_min = -inf; });
  EXPECT_EQ(importError(bag, {}, out()), bag + ": topic /scan message 0: range_min is -inf, expected a finite range [m]");
  EXPECT_FALSE(fs::exists(fs::path(out()) / "episode.json"));
  writeLaserBag(bag, [](sensor_msgs::LaserScan&) {});
  EXPECT_EQ(importError(bag, {}, out()), "");
  EXPECT_EQ(RecordedEpisode(out()).sensors().lidar.model.max_range_m, 5.0);
}

// Cloud points whose norm is beyond float range are invalid points, not an infinite model range.
TEST_F(Ros1ImportTest, CloudPointsBeyondFloatRangeAreInvalid) {
  if (!ros1BagSupported()) GTEST_SKIP() << "this build has no ROS1 bag support (LEASH_ROS1=OFF)";
  const std::string bag = (dir_ / "cloud.bag").string();
  {
    rosbag::Bag b;
    b.open(bag, rosbag::bagmode::Write);
    sensor_msgs::PointCloud2 c;
    c.header.stamp.fromNSec(1'000'000'000ULL);
    c.height = 1;
    c.width = 2;
    const char* names[] = {"x", "y", "z"};
    for (int f = 0; f < 3; ++f) {
      sensor_msgs::PointField pf;
      pf.name = names[f];
      pf.offset = static_cast<std::uint32_t>(4 * f);
      pf.datatype = sensor_msgs::PointField::FLOAT32;
      pf.count = 1;
      c.fields.push_back(pf);
    }
    c.point_step = 12;
    c.row_step = 24;
    const float v[6] = {3e38f, 3e38f, 0.0f, 3.0f, 4.0f, 0.0f};
    c.data.resize(sizeof v);
    std::memcpy(c.data.data(), v, sizeof v);
    b.write("/points", c.header.stamp, c);
    b.close();
  }
  ASSERT_EQ(importError(bag, {}, out()), "");
  RecordedEpisode ep(out());
  EXPECT_EQ(ep.sensors().lidar.model.max_range_m, 5.0);
  SensorFrame frame;
  ep.step({}, frame, nullptr);
  ASSERT_EQ(frame.lidar.size(), 1u);
  EXPECT_FALSE(frame.lidar[0].points[0].valid);
  EXPECT_TRUE(frame.lidar[0].points[1].valid);
}

TEST_F(Ros1ImportTest, PointCloudAndOdometryImport) {
  if (!ros1BagSupported()) GTEST_SKIP() << "this build has no ROS1 bag support (LEASH_ROS1=OFF)";
  const std::string bag = (dir_ / "written.bag").string();
  writeBag(bag, false);
  Ros1ImportOptions options;
  options.step_ns = 20'000'000;
  options.name = "cloud";
  importRos1Bag(bag, options, out());
  RecordedEpisode ep(out());
  EXPECT_EQ(ep.info().name, "cloud");
  EXPECT_EQ(ep.sensors().lidar.model.num_rings, 2);
  EXPECT_NEAR(ep.sensors().odometry_rate_hz, 10.0, 1e-9);
  // Last message at 200 ms + 1 ms -> delivered in the step ending at 220 ms.
  EXPECT_EQ(ep.numSteps(), 11);
  std::vector<LidarScan> scans;
  std::vector<Odometry> odo;
  SensorFrame frame;
  while (!ep.done()) {
    ep.step({}, frame, nullptr);
    for (const auto& s : frame.lidar) scans.push_back(s);
    for (const auto& o : frame.odometry) odo.push_back(o);
    if (ep.stepIndex() == 1) {  // t = 0 odometry and the 1 ms cloud both in step 0
      EXPECT_EQ(frame.odometry.size(), 1u);
      EXPECT_EQ(frame.lidar.size(), 1u);
    }
  }
  ASSERT_EQ(scans.size(), 3u);
  ASSERT_EQ(odo.size(), 3u);
  for (int k = 0; k < 3; ++k) {
    const LidarScan& s = scans[static_cast<std::size_t>(k)];
    EXPECT_EQ(s.t_ns, 100'000'000LL * k + 1'000'000);
    ASSERT_EQ(s.num_rings, 2);
    ASSERT_EQ(s.azimuth_steps, 3);
    for (int a = 0; a < 3; ++a)
      for (int r = 0; r < 2; ++r) {
        const LidarPoint& p = s.points[static_cast<std::size_t>(a * 2 + r)];
        const int i = r * 3 + a;  // cloud row r, column a
        EXPECT_EQ(p.ring, r);
        if (i == 4) {
          EXPECT_FALSE(p.valid);
          EXPECT_EQ(p.range_m, 0.0f);
          continue;
        }
        ASSERT_TRUE(p.valid);
        EXPECT_EQ(p.x, 1.0f + static_cast<float>(i));
        EXPECT_EQ(p.y, static_cast<float>(k) - static_cast<float>(i));
        EXPECT_EQ(p.z, 0.5f);
        EXPECT_FLOAT_EQ(p.range_m, std::sqrt(p.x * p.x + p.y * p.y + 0.25f));
        EXPECT_FLOAT_EQ(p.azimuth_rad, std::atan2(p.y, p.x));
      }
    const Odometry& o = odo[static_cast<std::size_t>(k)];
    EXPECT_EQ(o.t_ns, 100'000'000LL * k);
    EXPECT_EQ(o.X_OR.x, 1.0 + k);
    EXPECT_EQ(o.X_OR.y, -2.0);
    EXPECT_NEAR(o.X_OR.yaw, 0.5, 1e-12);
    EXPECT_EQ(o.vx_mps, 0.7);
    EXPECT_EQ(o.vy_mps, 0.1);
    EXPECT_EQ(o.yaw_rate_radps, -0.3);
  }
}

TEST_F(Ros1ImportTest, AmbiguousOrConflictingTopicsAreErrors) {
  if (!ros1BagSupported()) GTEST_SKIP() << "this build has no ROS1 bag support (LEASH_ROS1=OFF)";
  const std::string bag = (dir_ / "many.bag").string();
  writeBag(bag, true);
  Ros1ImportOptions options;
  EXPECT_EQ(importError(bag, options, out()),
            bag + ": several sensor_msgs/LaserScan topics (/scan_a, /scan_b); set laser_scan_topic");
  options.laser_scan_topic = "/scan_b";
  EXPECT_EQ(importError(bag, options, out()),
            bag + ": both a sensor_msgs/LaserScan topic (/scan_b) and a sensor_msgs/PointCloud2 topic (/points); an "
                  "episode holds one LiDAR: set laser_scan_topic or point_cloud_topic to 'none'");
  options.point_cloud_topic = "none";
  EXPECT_EQ(importError(bag, options, out()), "");
  RecordedEpisode ep(out());
  EXPECT_EQ(ep.sensors().lidar.model.num_rings, 1);
}
#endif

}  // namespace
}  // namespace leash::recorded

// ROS1 bag reader: the real laser recording of ../shared/datasets/ros1_laser_people (skipped when
// absent), PointCloud2 / Odometry round trips through a bag this test writes, and corrupt input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "leash/core/error.h"
#include "leash/core/rng.h"
#include "leash/recorded/ros1_bag.h"

#ifdef LEASH_TEST_WRITE_BAGS
#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <sensor_msgs/PointCloud2.h>
#include <sensor_msgs/PointField.h>
#endif

namespace leash::recorded {
namespace {

namespace fs = std::filesystem;

const std::string kBag =
    std::string(LEASH_SHARED_DIR) + "/datasets/ros1_laser_people/demo_stationary_simple_environment.bag";

// GTEST_SKIP only leaves the function it is written in, so the check must stand in each test body.
#define LEASH_REQUIRE_REAL_BAG()                                                            \
  if (!fs::exists(kBag)) GTEST_SKIP() << "ROS1 laser bag " << kBag << " is absent (a fresh clone " \
                                      << "has no ../shared); real-bag checks skipped"

class Ros1BagTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!ros1BagSupported()) GTEST_SKIP() << "this build has no ROS1 bag support (LEASH_ROS1=OFF)";
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / (std::string("leash_ros1_") + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!dir_.empty()) fs::remove_all(dir_);
  }
  /// Copies the first `bytes` bytes of `from` to a new file in the temp dir.
  std::string truncatedCopy(const std::string& from, std::uintmax_t bytes, const std::string& name) {
    std::ifstream in(from, std::ios::binary);
    std::vector<char> buf(bytes);
    in.read(buf.data(), static_cast<std::streamsize>(bytes));
    const std::string path = (dir_ / name).string();
    std::ofstream(path, std::ios::binary).write(buf.data(), static_cast<std::streamsize>(in.gcount()));
    return path;
  }
  template <class Fn>
  static std::string inputErrorOf(Fn&& fn) {
    try {
      fn();
    } catch (const InputError& e) {
      return e.what();
    }
    return "(no InputError)";
  }
  fs::path dir_;
};

TEST_F(Ros1BagTest, ListsTopicsOfTheRealBag) {
  LEASH_REQUIRE_REAL_BAG();
  const Ros1Bag bag(kBag);
  const auto topics = bag.topics();
  ASSERT_EQ(topics.size(), 1u);
  EXPECT_EQ(topics[0].topic, "/scan");
  EXPECT_EQ(topics[0].type, "sensor_msgs/LaserScan");
  EXPECT_EQ(topics[0].message_count, 1265u);
}

TEST_F(Ros1BagTest, ReadsEveryScanOfTheRealBag) {
  LEASH_REQUIRE_REAL_BAG();
  const Ros1Bag bag(kBag);
  const auto scans = bag.readLaserScans("/scan");
  ASSERT_EQ(scans.size(), 1265u);
  std::vector<double> dt_s;
  std::size_t returns = 0;
  for (std::size_t i = 0; i < scans.size(); ++i) {
    const LaserScanMsg& s = scans[i];
    ASSERT_EQ(s.ranges_m.size(), 512u) << "scan " << i;
    EXPECT_FLOAT_EQ(s.range_max_m, 5.6f);
    EXPECT_EQ(s.frame_id, "laser");
    // 512 beams over the 180 deg field of view.
    EXPECT_NEAR((s.angle_max_rad - s.angle_min_rad) / s.angle_increment_rad, 511.0, 1.0);
    EXPECT_NEAR(s.angle_max_rad - s.angle_min_rad, M_PI, 2.0 * s.angle_increment_rad);
    for (float r : s.ranges_m)
      if (std::isfinite(r) && r >= s.range_min_m && r <= s.range_max_m) ++returns;
    if (i > 0) {
      ASSERT_GT(s.stamp_ns, scans[i - 1].stamp_ns) << "scan " << i;
      dt_s.push_back(nsToSeconds(s.stamp_ns - scans[i - 1].stamp_ns));
    }
  }
  // 10 Hz: the median stamp interval is 0.1 s, the whole recording about 126 s.
  std::sort(dt_s.begin(), dt_s.end());
  EXPECT_NEAR(dt_s[dt_s.size() / 2], 0.1, 0.005);
  EXPECT_NEAR(nsToSeconds(scans.back().stamp_ns - scans.front().stamp_ns), 126.0, 0.5);
  // An open room: about a third of the beams hit something within range (33.5% measured).
  const double valid = static_cast<double>(returns) / (static_cast<double>(scans.size()) * 512.0);
  EXPECT_GT(valid, 0.2);
  EXPECT_LT(valid, 0.5);
  std::printf("1265 scans, median stamp interval %.4f s, span %.2f s, %.1f%% valid returns\n",
              dt_s[dt_s.size() / 2], nsToSeconds(scans.back().stamp_ns - scans.front().stamp_ns),
              100.0 * valid);
}

TEST_F(Ros1BagTest, MissingTopicAndWrongTypeAreInputErrors) {
  LEASH_REQUIRE_REAL_BAG();
  const Ros1Bag bag(kBag);
  EXPECT_EQ(inputErrorOf([&] { bag.readLaserScans("/laser"); }),
            kBag + ": no topic /laser in the bag (topics: /scan)");
  EXPECT_EQ(inputErrorOf([&] { bag.readOdometry("/scan"); }),
            kBag + ": topic /scan has type sensor_msgs/LaserScan, not nav_msgs/Odometry");
  EXPECT_EQ(inputErrorOf([&] { bag.readPointClouds("/scan"); }),
            kBag + ": topic /scan has type sensor_msgs/LaserScan, not sensor_msgs/PointCloud2");
}

TEST_F(Ros1BagTest, TruncatedCopiesAreInputErrorsNeverCrashes) {
  LEASH_REQUIRE_REAL_BAG();
  const std::uintmax_t size = fs::file_size(kBag);
  const std::uintmax_t cuts[] = {0, 5, 13, 100, 4096, size / 3, size / 2, size - 1000, size - 1};
  for (std::uintmax_t cut : cuts) {
    SCOPED_TRACE("truncated to " + std::to_string(cut) + " bytes");
    const std::string path = truncatedCopy(kBag, cut, "cut_" + std::to_string(cut) + ".bag");
    const std::string msg = inputErrorOf([&] {
      const Ros1Bag bag(path);
      bag.readLaserScans("/scan");
    });
    EXPECT_EQ(msg.rfind(path + ": cannot read ROS1 bag: ", 0), 0u) << msg;
  }
}

TEST_F(Ros1BagTest, CorruptedBytesGiveDataOrInputErrorNeverCrashes) {
  LEASH_REQUIRE_REAL_BAG();
  // Unchecked, rosbag_storage follows corrupt offsets out of its buffers (segfaults were seen with a
  // few flipped bytes of the index); the reader's structural check must turn those into InputError.
  std::ifstream in(kBag, std::ios::binary);
  const std::vector<char> original((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  Rng rng(11, "test_ros1_bag.corrupt");
  const auto n = static_cast<std::int64_t>(original.size());
  std::size_t errors = 0;
  for (int trial = 0; trial < 60; ++trial) {
    std::vector<char> bytes = original;
    // A third each: anywhere, the first 4 KiB (bag header, first records), the last 60 KB (index).
    const std::int64_t lo = trial % 3 == 1 ? 13 : trial % 3 == 2 ? n - 60000 : 0;
    const std::int64_t hi = trial % 3 == 1 ? 4095 : n - 1;
    for (int k = 0; k < 8; ++k)
      bytes[static_cast<std::size_t>(rng.uniformInt(lo, hi))] ^= static_cast<char>(rng.uniformInt(1, 255));
    const std::string path = (dir_ / "corrupt.bag").string();
    std::ofstream(path, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    try {
      const Ros1Bag bag(path);
      bag.topics();
      bag.readLaserScans("/scan");
    } catch (const InputError& e) {
      ++errors;
      EXPECT_EQ(std::string(e.what()).rfind(path + ": ", 0), 0u) << e.what();
    }
  }
  EXPECT_GT(errors, 0u);  // some of the damage must have been detected
}

TEST_F(Ros1BagTest, GarbageAndMissingFilesAreInputErrors) {
  Rng rng(7, "test_ros1_bag.garbage");
  std::vector<char> bytes(64 * 1024);
  for (char& b : bytes) b = static_cast<char>(static_cast<int>(rng.uniform(0.0, 256.0)) - 128);
  const std::string garbage = (dir_ / "garbage.bag").string();
  std::ofstream(garbage, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  EXPECT_EQ(inputErrorOf([&] { Ros1Bag bag(garbage); }),
            garbage + ": cannot read ROS1 bag: not a ROS1 bag 2.0: the file does not start with '#ROSBAG V2.0'");
  // A valid version line followed by garbage.
  const std::string fake = (dir_ / "fake.bag").string();
  {
    std::ofstream out(fake, std::ios::binary);
    out << "#ROSBAG V2.0\n";
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  }
  const std::string fake_msg = inputErrorOf([&] {
    const Ros1Bag bag(fake);
    bag.topics();
  });
  EXPECT_EQ(fake_msg.rfind(fake + ": cannot read ROS1 bag: ", 0), 0u) << fake_msg;
  const std::string missing = (dir_ / "none.bag").string();
  const std::string missing_msg = inputErrorOf([&] { Ros1Bag bag(missing); });
  EXPECT_EQ(missing_msg.rfind(missing + ": cannot read ROS1 bag: ", 0), 0u) << missing_msg;
}

#ifdef LEASH_TEST_WRITE_BAGS
/// Writes a bag with a PointCloud2 topic (x, y, z float32 plus a padding "intensity" field, one
/// deliberately short cloud on /bad_cloud) and an Odometry topic, its chunks compressed as given.
void writeTestBag(const std::string& path,
                  rosbag::CompressionType compression = rosbag::compression::Uncompressed) {
  rosbag::Bag bag;
  bag.open(path, rosbag::bagmode::Write);
  bag.setCompression(compression);
  for (int k = 0; k < 3; ++k) {
    sensor_msgs::PointCloud2 c;
    c.header.stamp.fromNSec(1'000'000'000ULL + 100'000'000ULL * static_cast<unsigned>(k));
    c.header.frame_id = "velodyne";
    c.height = 2;
    c.width = 3;
    const char* names[] = {"x", "y", "z", "intensity"};
    for (int f = 0; f < 4; ++f) {
      sensor_msgs::PointField pf;
      pf.name = names[f];
      pf.offset = static_cast<std::uint32_t>(4 * f);
      pf.datatype = sensor_msgs::PointField::FLOAT32;
      pf.count = 1;
      c.fields.push_back(pf);
    }
    c.point_step = 20;  // 4 bytes of padding after intensity
    c.row_step = c.point_step * c.width;
    c.is_dense = true;
    c.data.assign(c.row_step * c.height, 0);
    for (std::uint32_t i = 0; i < 6; ++i) {
      const float v[4] = {static_cast<float>(k) + 0.5f * static_cast<float>(i), -static_cast<float>(i), 0.25f,
                          99.0f};
      std::memcpy(c.data.data() + i * c.point_step, v, sizeof v);
    }
    bag.write("/points", c.header.stamp, c);
    if (k == 0) {
      c.data.resize(c.data.size() - 1);
      bag.write("/bad_cloud", c.header.stamp, c);
    }
    nav_msgs::Odometry o;
    o.header.stamp = c.header.stamp;
    o.header.frame_id = "odom";
    o.child_frame_id = "base_link";
    o.pose.pose.position.x = 1.0 + k;
    o.pose.pose.position.y = -2.0;
    o.pose.pose.orientation.w = std::cos(0.25);
    o.pose.pose.orientation.z = std::sin(0.25);
    o.twist.twist.linear.x = 0.7;
    o.twist.twist.angular.z = -0.3;
    o.pose.covariance[0] = 0.01;
    o.twist.covariance[35] = 0.02;
    bag.write("/odom", c.header.stamp, o);
  }
  bag.close();
}

TEST_F(Ros1BagTest, PointCloudAndOdometryRoundTrip) {
  const std::string path = (dir_ / "written.bag").string();
  writeTestBag(path);
  const Ros1Bag bag(path);
  const auto topics = bag.topics();
  ASSERT_EQ(topics.size(), 3u);
  EXPECT_EQ(topics[0].topic, "/bad_cloud");
  EXPECT_EQ(topics[1].topic, "/odom");
  EXPECT_EQ(topics[1].type, "nav_msgs/Odometry");
  EXPECT_EQ(topics[1].message_count, 3u);
  EXPECT_EQ(topics[2].type, "sensor_msgs/PointCloud2");

  const auto clouds = bag.readPointClouds("/points");
  ASSERT_EQ(clouds.size(), 3u);
  for (int k = 0; k < 3; ++k) {
    const PointCloudMsg& c = clouds[static_cast<std::size_t>(k)];
    EXPECT_EQ(c.stamp_ns, 1'000'000'000 + 100'000'000 * k);
    EXPECT_EQ(c.record_time_ns, c.stamp_ns);
    EXPECT_EQ(c.frame_id, "velodyne");
    EXPECT_EQ(c.width, 3u);
    EXPECT_EQ(c.height, 2u);
    EXPECT_TRUE(c.is_dense);
    ASSERT_EQ(c.points.size(), 6u);
    for (std::size_t i = 0; i < 6; ++i) {
      EXPECT_EQ(c.points[i].x_m, static_cast<float>(k) + 0.5f * static_cast<float>(i));
      EXPECT_EQ(c.points[i].y_m, -static_cast<float>(i));
      EXPECT_EQ(c.points[i].z_m, 0.25f);
    }
  }
  EXPECT_EQ(inputErrorOf([&] { bag.readPointClouds("/bad_cloud"); }),
            path + ": topic /bad_cloud message 0: data has 119 bytes, height * row_step is 120");

  const auto odom = bag.readOdometry("/odom");
  ASSERT_EQ(odom.size(), 3u);
  EXPECT_EQ(odom[2].stamp_ns, 1'200'000'000);
  EXPECT_EQ(odom[2].frame_id, "odom");
  EXPECT_EQ(odom[2].child_frame_id, "base_link");
  EXPECT_EQ(odom[2].position_m[0], 3.0);
  EXPECT_EQ(odom[2].position_m[1], -2.0);
  EXPECT_EQ(odom[2].orientation_wxyz[0], std::cos(0.25));
  EXPECT_EQ(odom[2].orientation_wxyz[3], std::sin(0.25));
  EXPECT_EQ(odom[2].linear_mps[0], 0.7);
  EXPECT_EQ(odom[2].angular_radps[2], -0.3);
  EXPECT_EQ(odom[2].pose_covariance[0], 0.01);
  EXPECT_EQ(odom[2].twist_covariance[35], 0.02);
  EXPECT_EQ(inputErrorOf([&] { bag.readLaserScans("/odom"); }),
            path + ": topic /odom has type nav_msgs/Odometry, not sensor_msgs/LaserScan");
}

std::vector<char> readBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::vector<char>((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}
void writeBytes(const std::string& path, const std::vector<char>& bytes) {
  std::ofstream(path, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

TEST_F(Ros1BagTest, CompressedChunksReadLikeUncompressedOnes) {
  const std::string plain = (dir_ / "plain.bag").string();
  writeTestBag(plain);
  const auto clouds = Ros1Bag(plain).readPointClouds("/points");
  const auto odom = Ros1Bag(plain).readOdometry("/odom");
  for (const auto compression : {rosbag::compression::BZ2, rosbag::compression::LZ4}) {
    const std::string path = (dir_ / "compressed.bag").string();
    writeTestBag(path, compression);
    SCOPED_TRACE(compression == rosbag::compression::BZ2 ? "bz2" : "lz4");
    const Ros1Bag bag(path);
    const auto c = bag.readPointClouds("/points");
    ASSERT_EQ(c.size(), clouds.size());
    for (std::size_t i = 0; i < c.size(); ++i) {
      ASSERT_EQ(c[i].points.size(), clouds[i].points.size());
      for (std::size_t k = 0; k < c[i].points.size(); ++k) EXPECT_EQ(c[i].points[k].x_m, clouds[i].points[k].x_m);
    }
    const auto o = bag.readOdometry("/odom");
    ASSERT_EQ(o.size(), odom.size());
    EXPECT_EQ(o[2].position_m[0], odom[2].position_m[0]);
  }
}

// rosbag_storage follows the index entries of compressed chunks too: before, the structure check
// skipped them and a bz2 / lz4 bag whose index points outside its chunk crashed (SEGV).
TEST_F(Ros1BagTest, CorruptCompressedChunksAreInputErrorsNeverCrashes) {
  for (const auto compression : {rosbag::compression::BZ2, rosbag::compression::LZ4}) {
    const char* name = compression == rosbag::compression::BZ2 ? "bz2" : "lz4";
    SCOPED_TRACE(name);
    const std::string good = (dir_ / "good.bag").string();
    writeTestBag(good, compression);
    const std::vector<char> original = readBytes(good);
    const std::string path = (dir_ / "corrupt.bag").string();

    // The chunk claims more than the reader decompresses for one chunk.
    const std::string tag = std::string("compression=") + name;
    const auto chunk = std::search(original.begin(), original.end(), tag.begin(), tag.end());
    ASSERT_NE(chunk, original.end());
    const std::string size_tag = "size=";
    const auto size_at = std::search(chunk, original.end(), size_tag.begin(), size_tag.end()) + 5;
    std::vector<char> bytes = original;
    const auto size_pos = static_cast<std::size_t>(size_at - original.begin());
    bytes[size_pos + 3] = 0x40;  // 1 GiB and more
    writeBytes(path, bytes);
    const std::string huge = inputErrorOf([&] { Ros1Bag bag(path); });
    EXPECT_NE(huge.find(" bytes is more than the 256 MiB leash accepts for one chunk"), std::string::npos) << huge;
    // A size field one byte short or long.
    std::uint32_t size = 0;
    for (int i = 0; i < 4; ++i) size |= static_cast<std::uint32_t>(static_cast<std::uint8_t>(original[size_pos + i])) << (8 * i);
    for (const std::uint32_t claimed : {size - 1, size + 1, size / 2}) {
      bytes = original;
      for (int i = 0; i < 4; ++i) bytes[size_pos + i] = static_cast<char>(claimed >> (8 * i));
      writeBytes(path, bytes);
      const std::string expected = claimed == size / 2 ? "decompresses to more than the " + std::to_string(claimed) +
                                                             " bytes its size field says"
                                                       : "decompresses to " + std::to_string(size) +
                                                             " bytes, its size field says " + std::to_string(claimed);
      const std::string e = inputErrorOf([&] { Ros1Bag bag(path); });
      EXPECT_NE(e.find(": chunk at byte "), std::string::npos) << e;
      EXPECT_NE(e.find(expected), std::string::npos) << e;
    }

    Rng rng(13, std::string("test_ros1_bag.compressed.") + name);
    const auto n = static_cast<std::int64_t>(original.size());
    std::size_t errors = 0;
    for (int trial = 0; trial < 60; ++trial) {
      bytes = original;
      for (int k = 0; k < 4; ++k)
        bytes[static_cast<std::size_t>(rng.uniformInt(13, n - 1))] ^= static_cast<char>(rng.uniformInt(1, 255));
      writeBytes(path, bytes);
      try {
        const Ros1Bag bag(path);
        bag.topics();
        bag.readPointClouds("/points");
        bag.readOdometry("/odom");
      } catch (const InputError& e) {
        ++errors;
        EXPECT_EQ(std::string(e.what()).rfind(path + ": ", 0), 0u) << e.what();
      }
    }
    EXPECT_GT(errors, 30u);
  }
}
#endif

// The shared reproducers: small bz2 / lz4 bags whose index entries point at offset 0x10000000.
TEST_F(Ros1BagTest, CompressedChunkIndexOutsideItsChunkIsAnInputError) {
  const std::string dir = std::string(LEASH_SOURCE_DIR) + "/tests/datasets/recorded/reproducers/";
  for (const auto& [name, record] : {std::pair{"bag_bz2_corrupt_index_offset.bag", 6305},
                                     std::pair{"bag_lz4_corrupt_index_offset.bag", 6909}}) {
    const std::string path = dir + name;
    EXPECT_EQ(inputErrorOf([&] {
                const Ros1Bag bag(path);
                bag.readLaserScans("/scan");
              }),
              path + ": cannot read ROS1 bag: record at byte " + std::to_string(record) +
                  ": index entry 0 points at offset 268435456, which is not a message of its chunk");
  }
}

}  // namespace
}  // namespace leash::recorded

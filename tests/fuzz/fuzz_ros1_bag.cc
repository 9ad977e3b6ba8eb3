// libFuzzer target: the ROS1 bag reader and the importer. The input is a bag file: opened (structure
// check, rosbag_storage), every topic of a known type read, and, when it holds at most 256 messages,
// imported into an episode folder that is then replayed (what `leash import-ros1` does).
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>

#include "fuzz_support.h"
#include "leash/recorded/episode.h"
#include "leash/recorded/ros1_bag.h"
#include "leash/recorded/ros1_import.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = (leash::fuzz::scratchDir() / "input.bag").string();
  static const std::string out = (leash::fuzz::scratchDir() / "episode").string();
  leash::fuzz::writeFile(path, data, size);
  std::uint64_t messages = 0;
  leash::fuzz::expectOnlyProjectErrors([&] {
    const leash::recorded::Ros1Bag bag(path);
    for (const leash::recorded::BagTopicInfo& t : bag.topics()) {
      messages += t.message_count;
      leash::fuzz::expectOnlyProjectErrors([&] {
        if (t.type == "sensor_msgs/LaserScan") bag.readLaserScans(t.topic);
        if (t.type == "sensor_msgs/PointCloud2") bag.readPointClouds(t.topic);
        if (t.type == "nav_msgs/Odometry") bag.readOdometry(t.topic);
      });
    }
  });
  if (messages > 256) return 0;
  leash::fuzz::expectOnlyProjectErrors([&] {
    std::filesystem::remove_all(out);
    leash::recorded::importRos1Bag(path, {}, out);
    leash::recorded::RecordedEpisode episode(out);
    leash::SensorFrame frame;
    while (!episode.done()) episode.step({}, frame, nullptr);
  });
  return 0;
}

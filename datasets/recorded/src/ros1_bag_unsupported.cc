// Stand-in for builds configured with -DLEASH_ROS1=OFF: every bag open is a clear InputError.
#include "leash/core/error.h"
#include "leash/recorded/ros1_bag.h"

namespace leash::recorded {

bool ros1BagSupported() { return false; }

struct Ros1Bag::Impl {
  std::string path;
};

Ros1Bag::Ros1Bag(const std::string& path) {
  throw InputError(path + ": cannot read ROS1 bag: this build of leash has no ROS1 support "
                          "(configure with -DLEASH_ROS1=ON after scripts/install_deps.sh)");
}
Ros1Bag::~Ros1Bag() = default;
Ros1Bag::Ros1Bag(Ros1Bag&&) noexcept = default;
Ros1Bag& Ros1Bag::operator=(Ros1Bag&&) noexcept = default;
const std::string& Ros1Bag::path() const { return impl_->path; }
std::vector<BagTopicInfo> Ros1Bag::topics() const { return {}; }
std::vector<LaserScanMsg> Ros1Bag::readLaserScans(const std::string&) const { return {}; }
std::vector<PointCloudMsg> Ros1Bag::readPointClouds(const std::string&) const { return {}; }
std::vector<OdometryMsg> Ros1Bag::readOdometry(const std::string&) const { return {}; }

}  // namespace leash::recorded

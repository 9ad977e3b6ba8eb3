#include "leash/core/messages.h"

namespace leash {

void SensorFrame::clear() {
  odometry.clear();
  lidar.clear();
  depth.clear();
  detections.clear();
  aoa.clear();
}

bool SensorFrame::empty() const {
  return odometry.empty() && lidar.empty() && depth.empty() && detections.empty() && aoa.empty();
}

}  // namespace leash

namespace leash {

bool Source::currentTruth(GroundTruth&) { return false; }

void scrubTruth(SensorFrame& frame) {
  for (auto& scan : frame.lidar)
    for (auto& point : scan.points) point.hit_id = -1;
  for (auto& image : frame.detections)
    for (auto& d : image.detections) d.truth_id = -1;
}

}  // namespace leash

#include "leash/core/camera_intrinsics.h"

#include <cmath>

namespace leash {

double CameraIntrinsics::horizontalFovRad() const {
  return std::atan((cx + 0.5) / fx) + std::atan((width - 0.5 - cx) / fx);
}

double CameraIntrinsics::verticalFovRad() const {
  return std::atan((cy + 0.5) / fy) + std::atan((height - 0.5 - cy) / fy);
}

}  // namespace leash

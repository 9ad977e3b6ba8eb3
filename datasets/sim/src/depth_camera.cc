#include "leash/sim/depth_camera.h"

#include "gaussian_fill.h"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <utility>

#include "leash/core/error.h"

namespace leash::sim {

const char* cameraPlacementName(CameraPlacement placement) {
  switch (placement) {
    case CameraPlacement::kFront: return "front";
    case CameraPlacement::kLeft: return "left";
    case CameraPlacement::kRight: return "right";
    case CameraPlacement::kBack: return "back";
  }
  return "?";
}

PoseParams defaultCameraMount(CameraPlacement placement) {
  PoseParams p;
  p.z_m = 0.45;
  p.pitch_deg = 10.0;
  switch (placement) {
    case CameraPlacement::kFront: p.x_m = 0.4; break;
    case CameraPlacement::kLeft: p.y_m = 0.2; p.yaw_deg = 90.0; break;
    case CameraPlacement::kRight: p.y_m = -0.2; p.yaw_deg = -90.0; break;
    case CameraPlacement::kBack: p.x_m = -0.4; p.yaw_deg = 180.0; break;
  }
  return p;
}

void DepthCameraParams::validate() const {
  params::checkFields(*this);
  if (!(min_range_m < max_range_m))
    throw ParamError("min_range_m", "expected a number < max_range_m (" + params::formatNumber(max_range_m) +
                                        "), got " + params::formatNumber(min_range_m));
}

DepthCameraParams DepthCameraRigParams::withMount(CameraPlacement placement) {
  DepthCameraParams p;
  p.mount = defaultCameraMount(placement);
  return p;
}

const DepthCameraParams& DepthCameraRigParams::at(CameraPlacement placement) const {
  switch (placement) {
    case CameraPlacement::kFront: return front;
    case CameraPlacement::kLeft: return left;
    case CameraPlacement::kRight: return right;
    case CameraPlacement::kBack: break;
  }
  return back;
}

DepthCamera::DepthCamera(const DepthCameraParams& params, std::uint64_t seed, std::string_view stream_name)
    : DepthCamera(params, seed, stream_name,
                  std::make_shared<const PinholeRays>((params.validate(), params.intrinsics))) {}

namespace {

bool sameIntrinsics(const CameraIntrinsics& a, const CameraIntrinsics& b) {
  return a.width == b.width && a.height == b.height && a.fx == b.fx && a.fy == b.fy && a.cx == b.cx && a.cy == b.cy;
}

}  // namespace

DepthCamera::DepthCamera(const DepthCameraParams& params, std::uint64_t seed, std::string_view stream_name,
                         std::shared_ptr<const PinholeRays> rays)
    : params_((params.validate(), params)), rng_(seed, stream_name), rays_(std::move(rays)) {
  if (!rays_ || !sameIntrinsics(rays_->intrinsics(), params_.intrinsics))
    throw std::invalid_argument("DepthCamera: the shared pixel rays must be PinholeRays of the camera's intrinsics");
  Pose3 X_KC;
  X_KC.R << 0, 0, 1,  //
      -1, 0, 0,       //
      0, -1, 0;
  X_RC_ = params_.mount.toPose3() * X_KC;
  // No pixel can see farther than max_range / (smallest cosine off the axis): search to that length.
  const std::size_t n = rays_->size();
  double min_cos = 1.0;
  for (std::size_t i = 0; i < n; ++i) min_cos = std::min(min_cos, rays_->z()[i]);
  max_ray_m_ = params_.max_range_m / min_cos * (1.0 + 1e-9);
  range_m_.resize(n);
  hit_id_.resize(n);
  depth_.resize(n);
  normals_.resize(n);
}

void DepthCamera::render(RayCaster& caster, const Pose3& X_WR, TimeNs t_ns, DepthImage& image,
                         std::vector<std::int32_t>* hit_ids) {
  const Pose3 X_WC = X_WR * X_RC_;
  const std::size_t n = rays_->size();
  caster.castPinhole(X_WC, *rays_, max_ray_m_, range_m_.data(), hit_id_.data());

  image.t_ns = t_ns;
  image.width = params_.intrinsics.width;
  image.height = params_.intrinsics.height;
  image.depth_m.resize(n);
  if (hit_ids) hit_ids->resize(n);
  const double k = params_.depth_noise_per_m;
  // One standard normal per pixel for the whole image (ziggurat; a scalar Box-Muller draw per pixel
  // cost as much as the ray casting itself).
  if (k > 0.0) internal::fillStandardNormalZiggurat(rng_, normals_.data(), n);
  // Vectorised: a hit's range is infinite exactly where nothing was hit (id kNoHitId), so the depth
  // range test alone marks the invalid pixels; their noisy depth (possibly NaN) is computed and discarded.
  using ConstMap = Eigen::Map<const Eigen::ArrayXd>;
  const Eigen::Index m = static_cast<Eigen::Index>(n);
  const ConstMap range(range_m_.data(), m), depth_per_range(rays_->z(), m), normal(normals_.data(), m);
  const double min_z = params_.min_range_m, max_z = params_.max_range_m;
  Eigen::Map<Eigen::ArrayXd> z(depth_.data(), m);
  z = range * depth_per_range;
  const auto valid = z >= min_z && z <= max_z;
  Eigen::Map<Eigen::ArrayXf> out(image.depth_m.data(), m);
  if (k > 0.0) {
    const auto noisy = z + ((z * k) * z) * normal;  // z + k z^2 normal, in that order
    out = valid.select((noisy > 0.0).select(noisy, 0.0), 0.0).cast<float>();
  } else {
    out = valid.select((z > 0.0).select(z, 0.0), 0.0).cast<float>();
  }
  if (hit_ids) {
    std::int32_t* ids = hit_ids->data();
    for (std::size_t i = 0; i < n; ++i) {
      const bool pixel_valid = depth_[i] >= min_z && depth_[i] <= max_z;
      ids[i] = pixel_valid ? hit_id_[i] : kNoHitId;
    }
  }
}

std::vector<DepthCamera> makeDepthCameraRig(const DepthCameraRigParams& rig, std::uint64_t seed,
                                            std::string_view stream_prefix) {
  std::vector<DepthCamera> cameras;
  cameras.reserve(4);
  std::vector<std::shared_ptr<const PinholeRays>> rays;  // one per distinct intrinsics
  for (CameraPlacement p : {CameraPlacement::kFront, CameraPlacement::kLeft, CameraPlacement::kRight,
                            CameraPlacement::kBack}) {
    const std::string name = cameraPlacementName(p);
    try {
      const DepthCameraParams& params = rig.at(p);
      params.validate();
      std::shared_ptr<const PinholeRays> shared;
      for (const auto& r : rays)
        if (sameIntrinsics(r->intrinsics(), params.intrinsics)) shared = r;
      if (!shared) rays.push_back(shared = std::make_shared<const PinholeRays>(params.intrinsics));
      cameras.emplace_back(params, seed, std::string(stream_prefix) + "/" + name, shared);
    } catch (const ParamError& e) {
      throw e.prefixed(name);
    }
  }
  return cameras;
}

}  // namespace leash::sim

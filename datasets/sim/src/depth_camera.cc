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
  hits_.resize(n);
  normals_.resize(n);
}

void DepthCamera::render(RayCaster& caster, const Pose3& X_WR, TimeNs t_ns, DepthImage& image,
                         std::vector<std::int32_t>* hit_ids) {
  const Pose3 X_WC = X_WR * X_RC_;
  const std::size_t n = rays_->size();
  caster.castPinhole(X_WC, *rays_, max_ray_m_, hits_.data());

  image.t_ns = t_ns;
  image.width = params_.intrinsics.width;
  image.height = params_.intrinsics.height;
  image.depth_m.resize(n);
  if (hit_ids) hit_ids->resize(n);
  const double k = params_.depth_noise_per_m;
  // One standard normal per pixel for the whole image (ziggurat; a scalar Box-Muller draw per pixel
  // cost as much as the ray casting itself).
  if (k > 0.0) internal::fillStandardNormalZiggurat(rng_, normals_.data(), n);
  // Branch-free: a pixel's validity follows object edges and is poorly predicted. Invalid pixels
  // compute a (discarded, possibly infinite) noisy depth too.
  const double min_z = params_.min_range_m, max_z = params_.max_range_m;
  const double* depth_per_range = rays_->z();  // z_C of the unit ray: depth = range * this
  float* depth = image.depth_m.data();
  for (std::size_t i = 0; i < n; ++i) {
    const RayHit& h = hits_[i];
    const double z = h.range_m * depth_per_range[i];
    const bool valid = (h.id != kNoHitId) & (z >= min_z) & (z <= max_z);
    const double noisy = k > 0.0 ? z + k * z * z * normals_[i] : z;
    const float f = static_cast<float>(noisy > 0.0 ? noisy : 0.0);
    depth[i] = valid ? f : 0.0f;
  }
  if (hit_ids) {
    std::int32_t* ids = hit_ids->data();
    for (std::size_t i = 0; i < n; ++i) {
      const RayHit& h = hits_[i];
      const double z = h.range_m * depth_per_range[i];
      const bool valid = (h.id != kNoHitId) & (z >= min_z) & (z <= max_z);
      ids[i] = valid ? h.id : kNoHitId;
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

#pragma once
/// @file depth_camera.h
/// A stereo depth camera (RealSense-class): pinhole intrinsics, an extrinsic mount on the robot,
/// per-pixel depth along the optical axis with noise growing with the square of the depth, range
/// limits; and the robot's four cameras (front, left, right, back) as a rig.
///
/// Frames: R the robot base frame (x forward, y left, z up); K the camera BODY frame given by
/// `mount` (X_RK): x along the optical axis, y left, z up, so a yaw of 90 deg looks left and a
/// positive pitch looks down; C the optical frame of leash/core/camera_intrinsics.h (z along the
/// optical axis, x right, y down), fixed to K by x_C = -y_K, y_C = -z_K, z_C = x_K.
///
/// Noise model: stereo depth error grows as sigma_z = z^2 s / (f B) (s: sub-pixel disparity error,
/// f: focal length in pixels at the matching resolution, B: baseline). `depth_noise_per_m` is k in
/// sigma_z = k z^2; the default k = 0.0014 /m is s = 0.03 px at f = 430 px (848 x 480 matching) and
/// B = 5 cm (a RealSense D4xx on a well-textured scene): 1.4 mm at 1 m, 1.3 cm at 3 m, 5 cm at 6 m.
/// Intel's typical s = 0.08 px gives k = 0.0037 /m. Invalid pixels (no surface, or a true depth
/// outside [min_range_m, max_range_m]) are 0, as RealSense depth images mark them.

#include <array>
#include <cstdint>
#include <memory>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "leash/core/camera_intrinsics.h"
#include "leash/core/params.h"
#include "leash/core/pose.h"
#include "leash/core/rng.h"
#include "leash/core/time.h"
#include "leash/sim/ray_caster.h"

namespace leash::sim {

/// Where a camera of the four-camera rig sits.
enum class CameraPlacement { kFront, kLeft, kRight, kBack };

/// Spelling of a placement: "front", "left", "right", "back" (also the camera's stream suffix).
const char* cameraPlacementName(CameraPlacement placement);

/// Default mount of one rig camera on an ANYmal-sized base (0.8 m x 0.4 m body, cameras 0.45 m
/// above the ground): front (0.4, 0, 0.45) yaw 0, left (0, 0.2, 0.45) yaw 90 deg, right (0, -0.2,
/// 0.45) yaw -90 deg, back (-0.4, 0, 0.45) yaw 180 deg, all pitched 10 deg down so the ground is
/// visible from ~0.5 m and a standing person's head from ~3 m.
PoseParams defaultCameraMount(CameraPlacement placement);

/// Parameters of one depth camera.
struct DepthCameraParams {
  CameraIntrinsics intrinsics;         ///< pinhole model, 160 x 120 by default
  PoseParams mount;                    ///< X_RK, the camera body frame in the robot frame
  double rate_hz = 15.0;               ///< frame rate [Hz] (for the scheduler)
  double min_range_m = 0.2;            ///< depths below are invalid [m]
  double max_range_m = 6.0;            ///< depths beyond are invalid [m]
  double depth_noise_per_m = 0.0014;   ///< k of sigma_z = k z^2 [1/m]

  template <class V>
  void visit(V& v) {
    v.field("intrinsics", intrinsics, "pinhole intrinsics of the (rectified) depth image");
    v.field("mount", mount,
            "pose of the camera body frame (x = optical axis, y left, z up) in the robot frame; positive pitch "
            "looks down");
    v.field("rate_hz", rate_hz, "frame rate [Hz]; 15 Hz", params::inRange(0.1, 1000));
    v.field("min_range_m", min_range_m, "depths closer than this are invalid (0) [m]; 0.2 m for a D4xx at low "
            "resolution", params::atLeast(0));
    v.field("max_range_m", max_range_m,
            "depths beyond this are invalid (0) [m]; 6 m, where the z^2 noise reaches 5 cm", params::greaterThan(0));
    v.field("depth_noise_per_m", depth_noise_per_m,
            "k in the depth noise std sigma_z = k z^2 [1/m]; 0.0014 /m for a 5 cm baseline stereo camera "
            "(1.3 cm at 3 m); 0 = exact",
            params::inRange(0, 1));
  }
  /// Field bounds, then min_range_m < max_range_m.
  void validate() const;
};

/// A depth camera. Draws its noise from the stream Rng(seed, stream_name).
class DepthCamera {
 public:
  /// Throws ParamError if `params` is invalid.
  DepthCamera(const DepthCameraParams& params, std::uint64_t seed, std::string_view stream_name = "sensors/depth");
  /// The same, with the pixel rays of another camera of the same intrinsics (makeDepthCameraRig shares
  /// them: one copy stays in cache for the whole rig). Throws std::invalid_argument if `rays` is null or
  /// has other intrinsics, ParamError if `params` is invalid.
  DepthCamera(const DepthCameraParams& params, std::uint64_t seed, std::string_view stream_name,
              std::shared_ptr<const PinholeRays> rays);

  /// Renders one image from the robot pose X_WR at time t_ns into `image` (memory reused). If
  /// `hit_ids` is given it receives the id of the surface seen by each pixel (kNoHitId where the
  /// pixel is invalid): simulator ground truth, not sensor output. Noise: one standard normal per
  /// pixel (valid or not), row-major, drawn per image by a ziggurat.
  void render(RayCaster& caster, const Pose3& X_WR, TimeNs t_ns, DepthImage& image,
              std::vector<std::int32_t>* hit_ids = nullptr);

  /// The parameters.
  const DepthCameraParams& params() const { return params_; }
  /// The optical frame in the robot frame, X_RC = X_RK * X_KC.
  const Pose3& X_RC() const { return X_RC_; }

 private:
  DepthCameraParams params_;
  Pose3 X_RC_;
  Rng rng_;
  std::shared_ptr<const PinholeRays> rays_;    ///< unit ray per pixel in C (shared within a rig)
  double max_ray_m_ = 0.0;                     ///< longest ray that can still give a valid depth [m]
  std::vector<double> range_m_;     ///< range of each pixel's hit [m], per frame
  std::vector<std::int32_t> hit_id_;  ///< id of each pixel's hit, per frame
  std::vector<double> depth_;         ///< true depth of each pixel's hit [m], per frame
  std::vector<double> normals_;  ///< one standard normal per pixel, per frame
};

/// The robot's four depth cameras (YAML section `depth_cameras:`).
struct DepthCameraRigParams {
  DepthCameraParams front = withMount(CameraPlacement::kFront);  ///< looks forward
  DepthCameraParams left = withMount(CameraPlacement::kLeft);    ///< looks left
  DepthCameraParams right = withMount(CameraPlacement::kRight);  ///< looks right
  DepthCameraParams back = withMount(CameraPlacement::kBack);    ///< looks backward

  template <class V>
  void visit(V& v) {
    v.field("front", front, "the forward-looking camera");
    v.field("left", left, "the left-looking camera");
    v.field("right", right, "the right-looking camera");
    v.field("back", back, "the backward-looking camera");
  }
  void validate() const { params::checkFields(*this); }

  /// The camera at `placement`.
  const DepthCameraParams& at(CameraPlacement placement) const;
  /// The camera at `placement`, for editing.
  DepthCameraParams& at(CameraPlacement placement) {
    return const_cast<DepthCameraParams&>(static_cast<const DepthCameraRigParams&>(*this).at(placement));
  }
  /// Default camera parameters with the default mount at `placement`.
  static DepthCameraParams withMount(CameraPlacement placement);
};

/// The four cameras in the order front, left, right, back, streams `stream_prefix + "/" + name`
/// (e.g. "sensors/depth/front"). Throws ParamError (prefixed with the camera's name) if invalid.
std::vector<DepthCamera> makeDepthCameraRig(const DepthCameraRigParams& rig, std::uint64_t seed,
                                            std::string_view stream_prefix = "sensors/depth");

}  // namespace leash::sim

#pragma once
/// @file person_boxes.h
/// People's 3D boxes from the detector's 2D boxes and the depth image (paper, "Local Navigation":
/// "the detections are converted to 3D axis-aligned bounding boxes and removed from the depth
/// images so that wavemap only reconstructs the remaining static environment").
///
/// A detection's box is lifted to 3D from the median depth of the valid pixels in the central part
/// of the 2D box (the median is robust to the background showing beside and between the legs): the
/// person's visible surface lies at that depth, the body extends from depth_front_m in front of it
/// to depth_back_m behind it, and the box's rays bound it sideways. The box returned is the
/// axis-aligned hull of that frustum slice in the map frame, padded on every side. Given the static map,
/// pixels whose 3D point lies in a leaf of at least occluder_log_odds (the static scene seen occupied many
/// times: a chair in front of the person, the wall behind) do not count for the median, unless fewer than
/// min_valid_pixels others remain: a person partly behind a chair is placed at their own depth, not the
/// chair's.

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "leash/core/messages.h"
#include "leash/core/params.h"
#include "leash/core/pose.h"

namespace leash::mapping {

class OccupancyMap;

/// An axis-aligned box in the map frame M [m].
struct Box3 {
  Eigen::Vector3d min_M = Eigen::Vector3d::Zero();  ///< lowest corner [m]
  Eigen::Vector3d max_M = Eigen::Vector3d::Zero();  ///< highest corner [m]
  /// True if p_M lies inside or on the boundary.
  bool contains(const Eigen::Vector3d& p_M) const {
    return (p_M.array() >= min_M.array()).all() && (p_M.array() <= max_M.array()).all();
  }
};

/// `person_boxes: {...}`.
struct PersonBoxParams {
  double center_fraction = 0.5;  ///< the median uses the central part of the 2D box: this share of its width and height
  int min_valid_pixels = 3;      ///< fewer valid depths in that part: no box
  double depth_front_m = 0.3;    ///< the box starts this far in front of the median depth [m]
  double depth_back_m = 0.6;     ///< and ends this far behind it [m]
  double padding_m = 0.1;        ///< added on every side of the box in M [m]
  double max_range_m = 6.0;      ///< depths beyond are not used [m]
  double occluder_log_odds = 3.0;  ///< with a map, pixels in leaves of at least this log-odds do not count

  template <class V>
  void visit(V& v) {
    v.field("center_fraction", center_fraction,
            "the median depth is taken over the central part of the 2D box, this share of its width and of its "
            "height, so the background beside and between the legs does not count; 1 = the whole box",
            params::inHalfOpenRange(0, 1));
    v.field("min_valid_pixels", min_valid_pixels,
            "with fewer valid depths in the central part there is no 3D box (the person is not removed)",
            params::inRange(1, 10000));
    v.field("depth_front_m", depth_front_m,
            "the 3D box begins this far in front of the median depth (arms, depth noise) [m]", params::inRange(0, 10));
    v.field("depth_back_m", depth_back_m,
            "the 3D box ends this far behind the median depth (the body's thickness, the far arm) [m]",
            params::inRange(0, 10));
    v.field("padding_m", padding_m, "margin added on every side of the axis-aligned box [m]", params::inRange(0, 10));
    v.field("max_range_m", max_range_m, "depths beyond this do not count for the median [m]",
            params::inHalfOpenRange(0, 1000));
    v.field("occluder_log_odds", occluder_log_odds,
            "pixels whose 3D point lies in a map leaf of at least this log-odds (the static scene, seen occupied many "
            "times: a chair in front of the person, a wall behind) do not count for the median, unless fewer than "
            "min_valid_pixels others remain; 3 = four hits net of misses at the map's 0.85 / -0.4, as the LiDAR "
            "people source's static_map_sure_log_odds; above the map's log_odds_max: every pixel counts (nav_blocker "
            "course_blocked seed 9: a bystander behind the left chair was boxed at the chair's depth, 1-1.5 m short)",
            params::inRange(0, 1000));
  }
  void validate() const { params::checkFields(*this); }
};

/// The 3D box of one detection in camera `camera`'s image, whose depth image `image` was captured at
/// the same time, with the camera's optical frame at X_MC in the map frame. nullopt when fewer than
/// min_valid_pixels pixel centres of the box's central part carry a valid depth (0 < depth <=
/// max_range_m and >= camera.min_range_m) or when an edge of the box is not finite. Detections of
/// any class are lifted; personBoxes filters. Throws ParamError if `params` is invalid,
/// std::invalid_argument if the image does not match the camera's intrinsics.
std::optional<Box3> personBox(const Detection2D& detection, const DepthImage& image, const CameraInfo& camera,
                              const Pose3& X_MC, const PersonBoxParams& params,
                              const OccupancyMap* static_map = nullptr);

/// The boxes of every person detection (class_id == kPersonClassId) of `detections`, in their order,
/// skipping those personBox gives none for. Throws as personBox.
std::vector<Box3> personBoxes(const DetectionFrame& detections, const DepthImage& image, const CameraInfo& camera,
                              const Pose3& X_MC, const PersonBoxParams& params,
                              const OccupancyMap* static_map = nullptr);

/// Sets to 0 (invalid) every pixel of `image` whose 3D point in M lies inside one of `boxes`, and
/// returns how many it cleared. OccupancyMap::integrate does the same on its own copy; this serves
/// callers that feed other maps the same data. Throws std::invalid_argument as personBox.
int maskBoxes(DepthImage& image, const CameraIntrinsics& intrinsics, const Pose3& X_MC, const std::vector<Box3>& boxes);

}  // namespace leash::mapping

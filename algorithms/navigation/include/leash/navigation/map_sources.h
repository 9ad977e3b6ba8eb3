#pragma once
/// @file map_sources.h
/// The RMP planner's sources from the robot's own sensors (paper, "Local Navigation"): the static
/// obstacles from the multi-resolution occupancy map (mapping::OccupancyMap) fused from every depth
/// image, and the people as 3D boxes lifted from the detector's 2D boxes with the matching depth image
/// (mapping::personBoxes), removed from the images before they are mapped. No ground truth is read
/// (Detection2D::truth_id is never looked at).
///
/// Frames: the map frame is the odometry frame O (ground at z = 0). An image captured at t is placed
/// at X_MC = X_OR(t).toPose3() * camera.X_RC, X_OR(t) interpolated in the odometry received so far
/// (linear in x, y and the wrapped yaw; before the first message: the nearest one, or identity with
/// none; after the last: the last one, extrapolated by at most nothing).
///
/// Timing: a camera's detections arrive detector_latency_ns after the capture, its depth image
/// latency_ns after it (typically earlier). An image from a camera with a detector waits for the
/// detection frame of the same camera and capture time, at most `detection_wait_s` past the time the
/// detections were due; then it is integrated with whatever boxes exist. Images of cameras without a
/// detector are integrated on arrival.
///
/// Which pixels are removed before an image is mapped: those inside the boxes of its own detection
/// frame, inside any box lifted (every camera, leader included) in the last `exclusion_buffer_s`, and
/// inside the planner's people buffer.
///
/// The leader: of the boxes lifted from one detection frame, the one whose centre is nearest
/// (horizontally) the tracker's leader estimate, if within `leader_radius_m` and the tracker is locked,
/// is the leader's own: it reaches PeopleSource::boxes marked `leader`, and the people policy avoids it
/// only near the base (PeoplePolicyParams::leader_within_m), so that it does not fight the goal beside the
/// leader. A lost track's last known position or a tentative hypothesis marks no box (whoever walks
/// there now is avoided like anyone). Every lifted box, the leader's included, is removed from the map.

#include <cstdint>
#include <deque>
#include <memory>
#include <vector>

#include "leash/core/messages.h"
#include "leash/core/params.h"
#include "leash/mapping/map_params.h"
#include "leash/mapping/occupancy_map.h"
#include "leash/mapping/person_boxes.h"
#include "leash/navigation/lidar_people.h"
#include "leash/navigation/obstacle_source.h"
#include "leash/navigation/rmp_planner.h"

namespace leash::navigation {

/// The perception parameters shared by the map and people sources (see the file comment).
struct DepthPerceptionParams {
  mapping::PersonBoxParams person_boxes;  ///< lifting 2D detections to 3D boxes
  double leader_radius_m = 1.0;           ///< the leader's own box: nearest the leader estimate, within this [m]
  double detection_wait_s = 0.1;          ///< longest wait for an image's detections beyond their latency [s]
  double exclusion_buffer_s = 1.0;        ///< lifted boxes stay out of the map this long [s]
  double odometry_history_s = 2.0;        ///< odometry kept to place images at their capture time [s]

  template <class V>
  void visit(V& v) {
    v.field("person_boxes", person_boxes, "how people's 3D boxes are lifted from the detector's boxes and the depth image");
    v.field("leader_radius_m", leader_radius_m,
            "the box whose centre is horizontally nearest the tracker's leader estimate, if within this and the tracker "
            "is locked (not lost or tentative), is the leader's own: the people policy avoids it only within rmp.people.leader_within_m of the base (it stays "
            "out of the map) [m]; 0 = no box is the leader's (avoided like anyone)",
            params::inRange(0, 10));
    v.field("detection_wait_s", detection_wait_s,
            "a depth image waits for its camera's detections (same capture time) at most this long past their "
            "latency, then it is mapped without them [s]",
            params::inRange(0, 5));
    v.field("exclusion_buffer_s", exclusion_buffer_s,
            "every lifted box (the leader's included) keeps its pixels out of the map for this long [s]",
            params::inRange(0, 10));
    v.field("odometry_history_s", odometry_history_s,
            "odometry kept to place an image at the base's pose at its capture time [s]", params::inRange(0.1, 60));
  }
  void validate() const { params::checkFields(*this); }
};

/// The obstacle query the map source answers with.
enum class MapQuery {
  kMultiResolution,  ///< OccupancyMap::obstacleCells (the paper's planner, `rmp`)
  kFlat,             ///< OccupancyMap::flatObstacleCells (the ablation, `rmp_flat`)
};

/// The odometry, the images waiting for their detections and the boxes lifted from them, shared by a
/// MapObstacleSource and a DepthPeopleSource of one planner. Not thread-safe.
class DepthPerception {
 public:
  /// One depth image ready to be mapped.
  struct ReadyImage {
    CameraDepthFrame frame;             ///< the image
    Pose3 X_MC;                         ///< its optical frame in O at capture
    std::vector<mapping::Box3> boxes;   ///< its own detections' boxes (empty if none came)
  };

  /// Throws ParamError for invalid params.
  DepthPerception(const SensorSuite& suite, const DepthPerceptionParams& params);
  /// Takes in what `input.messages` delivered (once per input.t_ns; later calls with the same time do
  /// nothing): odometry, depth images and detection frames, lifting the boxes of every detection frame
  /// whose image is here. Throws std::invalid_argument for a message naming a camera the suite lacks or
  /// an image whose size does not match its camera.
  void update(const PlannerInput& input);
  /// The images that became ready in the last update, in capture order.
  const std::vector<ReadyImage>& ready() const { return ready_; }
  /// The boxes of people other than the leader lifted in the last update (O, capture time).
  const std::vector<PersonBox>& newPeople() const { return new_people_; }
  /// Every box lifted in the last exclusion_buffer_s (leader included), in O.
  std::vector<mapping::Box3> recentBoxes() const;
  /// The same with their capture times.
  const std::deque<std::pair<TimeNs, mapping::Box3>>& recentTimedBoxes() const { return recent_; }
  /// The robot's sensors.
  const SensorSuite& suite() const { return suite_; }
  /// The base's pose in O at capture time t (see the file comment).
  Pose2 poseAt(TimeNs t_ns) const;
  /// The static map whose sure leaves the people's boxes look past (mapping::personBox, occluder_log_odds):
  /// null = none; it must outlive this perception.
  void setStaticMap(const mapping::OccupancyMap* map) { static_map_ = map; }

 private:
  struct Pending {
    CameraDepthFrame frame;
    TimeNs due_ns = 0;  // past this, integrate without detections
  };
  void lift(const DetectionFrame& detections, ReadyImage& image, const PlannerInput& input);

  SensorSuite suite_;
  DepthPerceptionParams p_;
  bool updated_ = false;
  TimeNs last_update_ns_ = 0;
  std::deque<Odometry> odometry_;
  std::deque<Pending> pending_;
  std::deque<DetectionFrame> unmatched_;  // detections whose image has not come (yet)
  std::deque<std::pair<TimeNs, mapping::Box3>> recent_;
  std::vector<ReadyImage> ready_;
  std::vector<PersonBox> new_people_;
  const mapping::OccupancyMap* static_map_ = nullptr;
};

/// Static obstacles from a mapping::OccupancyMap fed every ready depth image of the shared perception.
class MapObstacleSource final : public ObstacleSource {
 public:
  /// Throws ParamError for invalid map params, std::invalid_argument for a null perception.
  MapObstacleSource(std::shared_ptr<DepthPerception> perception, const mapping::MapParams& map, MapQuery query);
  void integrate(const PlannerInput& input, const std::vector<PersonBox>& people) override;
  /// The map's multi-resolution or flat cells around p_O (cells below the ground cut are the map's to drop).
  void cellsAround(const Eigen::Vector3d& p_O, std::vector<Obstacle>& cells) override;
  /// The map.
  const mapping::OccupancyMap& map() const { return map_; }

 private:
  std::shared_ptr<DepthPerception> perception_;
  mapping::OccupancyMap map_;
  MapQuery query_;
  std::vector<mapping::ObstacleCell> map_cells_;
  std::vector<mapping::Box3> exclusions_;
};

/// People's 3D boxes from the shared perception (the leader's own marked), and with a LiDAR people
/// source (lidar_people.h) the people near the base that only the LiDAR sees.
class DepthPeopleSource final : public PeopleSource {
 public:
  /// Camera boxes only. Throws std::invalid_argument for a null perception.
  explicit DepthPeopleSource(std::shared_ptr<DepthPerception> perception);
  /// Camera boxes, and if `lidar.enabled` and the suite has a LiDAR, the LiDAR people of every scan
  /// delivered, each placed with the perception's odometry at the scan's start and end, explained by the
  /// boxes lifted in the perception's exclusion buffer, checked against `map` (may be null; it must
  /// outlive this source) and marked the leader's within the perception's leader_radius_m of the
  /// tracker's estimate. Throws ParamError for invalid `lidar` params.
  DepthPeopleSource(std::shared_ptr<DepthPerception> perception, const LidarPeopleParams& lidar,
                    const mapping::OccupancyMap* map, double leader_radius_m);
  void boxes(const PlannerInput& input, std::vector<PersonBox>& boxes) override;
  /// The LiDAR people source (null when off or without a LiDAR), for tests and logs.
  const LidarPeople* lidarPeople() const { return lidar_.get(); }

 private:
  std::shared_ptr<DepthPerception> perception_;
  std::unique_ptr<LidarPeople> lidar_;
  const mapping::OccupancyMap* map_ = nullptr;
  double leader_radius_m_ = 0.0;
  std::vector<TimedBox> camera_boxes_;
};

/// `planner: {type: rmp|rmp_flat, rmp: {...}}`: the RMP planner's params, the map's and the perception's.
struct RmpMapPlannerParams : RmpPlannerParams {
  mapping::MapParams map;             ///< the occupancy map
  DepthPerceptionParams perception;   ///< people's boxes, the leader's box, timing
  LidarPeopleParams lidar_people;     ///< people near the base from the LiDAR (an addition to the paper's planner)

  template <class V>
  void visit(V& v) {
    RmpPlannerParams::visit(v);
    v.field("map", map, "the multi-resolution occupancy map fused from the four depth images");
    v.field("perception", perception, "people's 3D boxes from the detections and the depth images, the leader's own box");
    v.field("lidar_people", lidar_people,
            "people near the base from the LiDAR's scan that no camera box explains (the cameras miss the base's "
            "diagonals); an addition to the paper's planner, which takes people from the detector's boxes only");
  }
  /// Also throws ParamError when static_obstacles.finest_cell_m differs from map.resolution_m.
  void validate() const;
};

/// The box in O as a PersonBox stamped t_ns.
PersonBox toPersonBox(const mapping::Box3& box, TimeNs t_ns);
/// The PersonBox as a Box3.
mapping::Box3 toBox3(const PersonBox& box);
/// The map's cell as the planner's obstacle.
inline Obstacle toObstacle(const mapping::ObstacleCell& cell) { return {cell.center, cell.size_m}; }

/// The RMP planner on the map (query `query`) and the depth-lifted people of `suite`'s cameras.
/// Throws ParamError for invalid params.
std::unique_ptr<RmpPlanner> makeRmpMapPlanner(const RmpMapPlannerParams& params, const SensorSuite& suite, MapQuery query);

}  // namespace leash::navigation

#include "leash/navigation/map_sources.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include "leash/core/angles.h"
#include "leash/core/error.h"

namespace leash::navigation {

namespace {

TimeNs seconds(double s) { return static_cast<TimeNs>(std::llround(s * 1e9)); }

}  // namespace

void RmpMapPlannerParams::validate() const {
  params::checkFields(*this);
  if (std::abs(static_obstacles.finest_cell_m - map.resolution_m) > 1e-12)
    throw ParamError("static_obstacles.finest_cell_m",
                     "expected the map's finest cell (map.resolution_m = " + params::formatNumber(map.resolution_m) + "), got " +
                         params::formatNumber(static_obstacles.finest_cell_m));
}

PersonBox toPersonBox(const mapping::Box3& box, TimeNs t_ns) {
  PersonBox b;
  b.center = 0.5 * (box.min_M + box.max_M);
  b.half_extents = (0.5 * (box.max_M - box.min_M)).cwiseMax(0.0);
  b.t_ns = t_ns;
  return b;
}

mapping::Box3 toBox3(const PersonBox& box) { return {box.center - box.half_extents, box.center + box.half_extents}; }

DepthPerception::DepthPerception(const SensorSuite& suite, const DepthPerceptionParams& params)
    : suite_(suite), p_(params) {
  p_.validate();
}

Pose2 DepthPerception::poseAt(TimeNs t_ns) const {
  if (odometry_.empty()) return Pose2{};
  if (t_ns <= odometry_.front().t_ns) return odometry_.front().X_OR;
  if (t_ns >= odometry_.back().t_ns) return odometry_.back().X_OR;
  const auto after = std::lower_bound(odometry_.begin(), odometry_.end(), t_ns,
                                      [](const Odometry& o, TimeNs t) { return o.t_ns < t; });
  const Odometry& b = *after;
  const Odometry& a = *(after - 1);
  const double s = static_cast<double>(t_ns - a.t_ns) / static_cast<double>(b.t_ns - a.t_ns);
  Pose2 X;
  X.x = a.X_OR.x + s * (b.X_OR.x - a.X_OR.x);
  X.y = a.X_OR.y + s * (b.X_OR.y - a.X_OR.y);
  X.yaw = wrapToPi(a.X_OR.yaw + s * wrapToPi(b.X_OR.yaw - a.X_OR.yaw));
  return X;
}

std::vector<mapping::Box3> DepthPerception::recentBoxes() const {
  std::vector<mapping::Box3> out;
  out.reserve(recent_.size());
  for (const auto& tb : recent_) out.push_back(tb.second);
  return out;
}

void DepthPerception::lift(const DetectionFrame& detections, ReadyImage& image, const PlannerInput& input) {
  const CameraInfo& camera = suite_.cameras[static_cast<std::size_t>(image.frame.camera)];
  image.boxes = mapping::personBoxes(detections, image.frame.image, camera, image.X_MC, p_.person_boxes, static_map_);
  int leader = -1;
  // Only a locked track: a lost one's last known position or a tentative hypothesis may be anyone's now.
  if (input.leader.has_position && input.leader.state == tracking::TrackState::kLocked && p_.leader_radius_m > 0) {
    double best = p_.leader_radius_m;
    for (std::size_t i = 0; i < image.boxes.size(); ++i) {
      const Eigen::Vector3d c = 0.5 * (image.boxes[i].min_M + image.boxes[i].max_M);
      const double d = (c.head<2>() - input.leader.p_OL).norm();
      if (d <= best) {
        best = d;
        leader = static_cast<int>(i);
      }
    }
  }
  for (std::size_t i = 0; i < image.boxes.size(); ++i) {
    recent_.emplace_back(image.frame.image.t_ns, image.boxes[i]);
    PersonBox box = toPersonBox(image.boxes[i], image.frame.image.t_ns);
    box.leader = static_cast<int>(i) == leader;
    new_people_.push_back(box);
  }
}

void DepthPerception::update(const PlannerInput& input) {
  if (updated_ && input.t_ns == last_update_ns_) return;
  updated_ = true;
  last_update_ns_ = input.t_ns;
  ready_.clear();
  new_people_.clear();
  const SensorFrame& m = input.messages;
  const auto camera_of = [&](int index, const char* what) -> const CameraInfo& {
    if (index < 0 || static_cast<std::size_t>(index) >= suite_.cameras.size())
      throw std::invalid_argument(std::string("DepthPerception: a ") + what + " of camera " + std::to_string(index) +
                                  ", but the robot has " + std::to_string(suite_.cameras.size()) + " cameras");
    return suite_.cameras[static_cast<std::size_t>(index)];
  };

  for (const Odometry& o : m.odometry)
    if (odometry_.empty() || o.t_ns > odometry_.back().t_ns) odometry_.push_back(o);
  while (odometry_.size() > 2 && odometry_.front().t_ns < input.t_ns - seconds(p_.odometry_history_s))
    odometry_.pop_front();

  for (const CameraDepthFrame& f : m.depth) {
    const CameraInfo& camera = camera_of(f.camera, "depth image");
    if (f.image.width != camera.intrinsics.width || f.image.height != camera.intrinsics.height ||
        f.image.depth_m.size() != static_cast<std::size_t>(f.image.width) * static_cast<std::size_t>(f.image.height))
      throw std::invalid_argument("DepthPerception: a " + std::to_string(f.image.width) + "x" +
                                  std::to_string(f.image.height) + " depth image from camera " + camera.name + " (" +
                                  std::to_string(camera.intrinsics.width) + "x" +
                                  std::to_string(camera.intrinsics.height) + " expected)");
    const TimeNs due = camera.has_detector ? f.image.t_ns + camera.detector_latency_ns + seconds(p_.detection_wait_s)
                                           : f.image.t_ns;
    pending_.push_back({f, due});
  }
  for (const DetectionFrame& d : m.detections) {
    camera_of(d.camera, "detection frame");
    unmatched_.push_back(d);
  }

  // Match detection frames to their images; a matched or overdue image becomes ready.
  for (auto it = pending_.begin(); it != pending_.end();) {
    const auto det = std::find_if(unmatched_.begin(), unmatched_.end(), [&](const DetectionFrame& d) {
      return d.camera == it->frame.camera && d.t_ns == it->frame.image.t_ns;
    });
    if (det == unmatched_.end() && it->due_ns > input.t_ns) {
      ++it;
      continue;
    }
    ReadyImage image;
    image.frame = std::move(it->frame);
    const CameraInfo& camera = suite_.cameras[static_cast<std::size_t>(image.frame.camera)];
    image.X_MC = poseAt(image.frame.image.t_ns).toPose3() * camera.X_RC;
    if (det != unmatched_.end()) {
      lift(*det, image, input);
      unmatched_.erase(det);
    }
    ready_.push_back(std::move(image));
    it = pending_.erase(it);
  }
  std::stable_sort(ready_.begin(), ready_.end(),
                   [](const ReadyImage& a, const ReadyImage& b) { return a.frame.image.t_ns < b.frame.image.t_ns; });
  // Detections whose image never came (or came long ago) are dropped after the same wait.
  const TimeNs horizon = input.t_ns - seconds(p_.detection_wait_s + p_.exclusion_buffer_s);
  unmatched_.erase(std::remove_if(unmatched_.begin(), unmatched_.end(),
                                  [&](const DetectionFrame& d) { return d.t_ns < horizon; }),
                   unmatched_.end());
  const TimeNs oldest = input.t_ns - seconds(p_.exclusion_buffer_s);
  while (!recent_.empty() && recent_.front().first < oldest) recent_.pop_front();
}

MapObstacleSource::MapObstacleSource(std::shared_ptr<DepthPerception> perception, const mapping::MapParams& map,
                                     MapQuery query)
    : perception_(std::move(perception)), map_(map), query_(query) {
  if (!perception_) throw std::invalid_argument("MapObstacleSource: no perception");
}

void MapObstacleSource::integrate(const PlannerInput& input, const std::vector<PersonBox>& people) {
  perception_->update(input);
  const std::vector<DepthPerception::ReadyImage>& ready = perception_->ready();
  if (ready.empty()) return;
  std::vector<mapping::Box3> shared = perception_->recentBoxes();
  for (const PersonBox& b : people) shared.push_back(toBox3(b));
  const std::vector<CameraInfo>& cameras = perception_->suite().cameras;
  for (const DepthPerception::ReadyImage& image : ready) {
    exclusions_ = shared;
    exclusions_.insert(exclusions_.end(), image.boxes.begin(), image.boxes.end());
    map_.integrate(image.frame.image, cameras[static_cast<std::size_t>(image.frame.camera)], image.X_MC, exclusions_);
  }
}

void MapObstacleSource::cellsAround(const Eigen::Vector3d& p_O, std::vector<Obstacle>& cells) {
  if (query_ == MapQuery::kFlat)
    map_.flatObstacleCells(p_O, map_cells_);
  else
    map_.obstacleCells(p_O, map_cells_);
  cells.clear();
  cells.reserve(map_cells_.size());
  for (const mapping::ObstacleCell& c : map_cells_) cells.push_back(toObstacle(c));
}

DepthPeopleSource::DepthPeopleSource(std::shared_ptr<DepthPerception> perception) : perception_(std::move(perception)) {
  if (!perception_) throw std::invalid_argument("DepthPeopleSource: no perception");
}

DepthPeopleSource::DepthPeopleSource(std::shared_ptr<DepthPerception> perception, const LidarPeopleParams& lidar,
                                     const mapping::OccupancyMap* map, double leader_radius_m)
    : DepthPeopleSource(std::move(perception)) {
  lidar.validate();
  if (lidar.enabled && perception_->suite().has_lidar) lidar_ = std::make_unique<LidarPeople>(lidar);
  map_ = map;
  leader_radius_m_ = leader_radius_m;
}

void DepthPeopleSource::boxes(const PlannerInput& input, std::vector<PersonBox>& boxes) {
  perception_->update(input);
  const std::vector<PersonBox>& fresh = perception_->newPeople();
  boxes.insert(boxes.end(), fresh.begin(), fresh.end());
  if (!lidar_ || input.messages.lidar.empty()) return;
  camera_boxes_.clear();
  for (const auto& tb : perception_->recentTimedBoxes()) camera_boxes_.push_back({tb.first, tb.second});
  const LidarInfo& info = perception_->suite().lidar;
  const TimeNs period_ns = info.model.rate_hz > 0 ? seconds(1.0 / info.model.rate_hz) : 0;
  for (const LidarScan& scan : input.messages.lidar)
    lidar_->update(scan, info, perception_->poseAt(scan.t_ns), perception_->poseAt(scan.t_ns + period_ns), camera_boxes_,
                   map_, input.leader.has_position, input.leader.p_OL, leader_radius_m_, boxes);
}

std::unique_ptr<RmpPlanner> makeRmpMapPlanner(const RmpMapPlannerParams& params, const SensorSuite& suite, MapQuery query) {
  params.validate();
  auto perception = std::make_shared<DepthPerception>(suite, params.perception);
  auto map = std::make_unique<MapObstacleSource>(perception, params.map, query);
  const mapping::OccupancyMap* map_view = &map->map();
  perception->setStaticMap(map_view);
  return std::make_unique<RmpPlanner>(
      params, suite, std::move(map),
      std::make_unique<DepthPeopleSource>(perception, params.lidar_people, map_view, params.perception.leader_radius_m));
}

}  // namespace leash::navigation

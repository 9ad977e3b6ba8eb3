#include "leash/sim/scene_simulator.h"

#include <cmath>
#include <cstdio>
#include <deque>
#include <limits>
#include <stdexcept>

#include "leash/core/angles.h"
#include "leash/core/error.h"
#include "leash/core/stopwatch.h"

namespace leash::sim {

namespace {

/// A recycled buffer from `pool`, or a new one.
template <class T>
T takeFrom(std::vector<T>& pool) {
  if (pool.empty()) return T{};
  T out = std::move(pool.back());
  pool.pop_back();
  return out;
}

TimeNs secondsToNsRounded(double s) { return static_cast<TimeNs>(std::llround(s * 1e9)); }

/// Nominal time of capture k of a sensor at rate_hz, counted from 0 [ns].
TimeNs nominalNs(std::int64_t k, double rate_hz) {
  return static_cast<TimeNs>(std::llround(static_cast<double>(k) * 1e9 / rate_hz));
}

}  // namespace

void SceneParams::validate() const {
  params::checkFields(*this);
  if (aoa.enabled && people.leader_id < 0)
    throw ParamError("aoa.enabled", "the AoA sensor needs a leader carrying the beacon: set people.leader_id, or "
                                    "aoa.enabled: false");
  if (aoa.enabled) {
    // One TDM cycle (ring_elements slots) must fit between two deliveries.
    const double cycle_s =
        static_cast<double>(aoa.rf.array.ring_elements) * aoa.rf.receiver.slot_samples / aoa.rf.receiver.sample_rate_hz;
    if (aoa.rate_hz * cycle_s > 1.0)
      throw ParamError("aoa.rate_hz", "expected at most " + params::formatNumber(1.0 / cycle_s) +
                                          " Hz (one TDM cycle takes " + params::formatNumber(cycle_s * 1e3) +
                                          " ms), got " + params::formatNumber(aoa.rate_hz));
  }
  // Person ids share the World's id space with the static obstacles.
  for (const auto& person : people.people) {
    for (const auto& b : geometry.boxes)
      if (b.id == person.id)
        throw ParamError("people.people", "person id " + std::to_string(person.id) +
                                              " is also the id of a box in geometry.boxes; ids are unique in the world");
    for (const auto& c : geometry.cylinders)
      if (c.id == person.id)
        throw ParamError("people.people", "person id " + std::to_string(person.id) +
                                              " is also the id of a cylinder in geometry.cylinders; ids are unique "
                                              "in the world");
  }
}

/// Messages waiting for their delivery time, one FIFO per message type (latency is constant per
/// type, so each FIFO is ordered by delivery time).
struct SceneSimulator::Pending {
  template <class T>
  struct Item {
    TimeNs deliver_ns;
    T message;
  };
  std::deque<Item<Odometry>> odometry;
  std::deque<Item<LidarScan>> lidar;
  std::deque<Item<CameraDepthFrame>> depth;
  std::deque<Item<DetectionFrame>> detections;
  std::deque<Item<AoaCycle>> aoa;
};

SceneSimulator::SceneSimulator(const SceneParams& params, std::uint64_t seed)
    : params_(params), pending_(std::make_unique<Pending>()) {
  params_.validate();
  step_ns_ = secondsToNsRounded(1.0 / params_.physics_rate_hz);
  total_steps_ = static_cast<std::int64_t>(std::ceil(params_.duration_s * params_.physics_rate_hz - 1e-9));
  end_ns_ = total_steps_ * step_ns_;

  world_ = std::make_unique<World>(params_.geometry);
  try {
    people_ = std::make_unique<People>(params_.people, *world_, seed);
  } catch (const ParamError& e) {
    throw e.prefixed("people");
  }
  try {
    robot_ = std::make_unique<RobotBase>(params_.robot, seed);
  } catch (const ParamError& e) {
    throw e.prefixed("robot");
  }
  caster_ = std::make_unique<RayCaster>(*world_);
  collision_ = std::make_unique<CollisionWorld>(*world_, robot_->footprint());
  // A person on the footprint at the start is a contact before anything moves, counted against every
  // planner alike (collisions_people): the scene's error, not the planner's.
  const Clearance at_start = collision_->query(robot_->X_WR());
  if (at_start.collision_people) {
    char where[96];
    std::snprintf(where, sizeof where, "(%.2f, %.2f) m", robot_->X_WR().x, robot_->X_WR().y);
    throw ParamError("people.people", "person id " + std::to_string(at_start.nearest_person_id) +
                                          " starts on the robot's footprint (the robot starts at " + where +
                                          "); start them clear of it");
  }

  suite_.footprint = robot_->footprint();
  suite_.limits = {params_.robot.max_vx_mps, params_.robot.max_vy_mps, params_.robot.max_yaw_rate_radps,
                   params_.robot.max_accel_mps2, params_.robot.max_yaw_accel_radps2};
  suite_.odometry_rate_hz = params_.robot.odometry.rate_hz;
  suite_.odometry_latency_ns = secondsToNsRounded(params_.robot.odometry.latency_s);

  if (params_.lidar.enabled) {
    lidar_ = std::make_unique<Lidar>(params_.lidar.sensor, seed, "sensors/lidar");
    suite_.has_lidar = true;
    suite_.lidar.model = params_.lidar.sensor.model;
    suite_.lidar.X_RL = lidar_->X_RL();
    suite_.lidar.range_noise_std_m = params_.lidar.sensor.range_noise_std_m;
    suite_.lidar.latency_ns = secondsToNsRounded(params_.lidar.latency_s);
  }
  if (params_.depth_cameras.enabled) {
    cameras_ = makeDepthCameraRig(params_.depth_cameras.rig, seed, "sensors/depth");
    const CameraPlacement order[] = {CameraPlacement::kFront, CameraPlacement::kLeft, CameraPlacement::kRight,
                                     CameraPlacement::kBack};
    for (std::size_t i = 0; i < cameras_.size(); ++i) {
      const auto& cp = cameras_[i].params();
      CameraInfo info;
      info.name = cameraPlacementName(order[i]);
      info.intrinsics = cp.intrinsics;
      info.X_RC = cameras_[i].X_RC();
      info.rate_hz = cp.rate_hz;
      info.min_range_m = cp.min_range_m;
      info.max_range_m = cp.max_range_m;
      info.latency_ns = secondsToNsRounded(params_.depth_cameras.latency_s);
      info.has_detector = params_.detector.enabled;
      info.detector_latency_ns = secondsToNsRounded(params_.detector.latency_s);
      suite_.cameras.push_back(info);
      if (params_.detector.enabled)
        detectors_.emplace_back(params_.detector, cp.intrinsics, seed, std::string("sensors/detector/") + info.name);
    }
    next_camera_ns_.assign(cameras_.size(), 0);
    camera_count_.assign(cameras_.size(), 0);
  }
  if (params_.aoa.enabled) {
    RfScenarioParams rf = params_.aoa.rf;
    rf.beacon.height_m = params_.beacon.height_m;
    try {
      rf_ = std::make_unique<RfWorldChannel>(params_.aoa.world, rf, *world_, robot_->X_WR(), seed);
    } catch (const ParamError& e) {
      throw e.prefixed("aoa");
    }
    suite_.has_aoa = true;
    suite_.aoa = rf_->info(params_.aoa.rate_hz, secondsToNsRounded(params_.aoa.latency_s));
  }
  // The people stand at their t = 0 positions (People's constructor); sensors first fire at the end of
  // the first step.
}

SceneSimulator::~SceneSimulator() = default;

std::optional<Eigen::Vector3d> SceneSimulator::beaconPositionW() const {
  const int li = people_->leaderIndex();
  if (li < 0) return std::nullopt;
  const PersonState& leader = people_->states()[static_cast<std::size_t>(li)];
  const double h = people_->leaderHeadingRad();
  const double c = std::cos(h), s = std::sin(h);
  const double fx = params_.beacon.offset_forward_m, fy = params_.beacon.offset_left_m;
  return Eigen::Vector3d(leader.p_W.x() + c * fx - s * fy, leader.p_W.y() + s * fx + c * fy, params_.beacon.height_m);
}

void SceneSimulator::step(const VelocityCommand& command, SensorFrame& frame, GroundTruth* truth) {
  if (done()) throw std::logic_error("SceneSimulator::step: the episode has ended (duration_s reached)");
  Stopwatch total;
  // Take back the big buffers the caller is done with (scans, images) so capture() reuses their memory
  // instead of allocating (and page-faulting) ~0.7 MB per scan.
  for (auto& scan : frame.lidar) lidar_pool_.push_back(std::move(scan));
  for (auto& image : frame.depth) depth_pool_.push_back(std::move(image.image));
  frame.clear();
  const double dt = nsToSeconds(step_ns_);
  {
    Stopwatch sw;
    robot_->step(command, dt);
    people_->step(now_ns_, dt, robot_->X_WR(), robot_->boundingRadiusM());
    timings_.physics_s.push_back(sw.elapsedCpuS());
  }
  now_ns_ += step_ns_;
  capture(now_ns_);
  deliver(frame);
  frame.t_ns = now_ns_;
  if (truth) {
    Stopwatch sw;
    fillTruth(*truth);
    timings_.physics_s.back() += sw.elapsedCpuS();
  }
  timings_.total_s += total.elapsedCpuS();
}

void SceneSimulator::capture(TimeNs t) {
  const Pose2& X_WR2 = robot_->X_WR();
  const Pose3 X_WR = X_WR2.toPose3();
  if (suite_.odometry_rate_hz > 0) {
    while (next_odometry_ns_ <= t) {
      ++odometry_count_;
      next_odometry_ns_ = nominalNs(odometry_count_, suite_.odometry_rate_hz);
      pending_->odometry.push_back({t + suite_.odometry_latency_ns, robot_->odometry(t)});
    }
  }
  if (lidar_) {
    if (next_lidar_ns_ <= t) {
      while (next_lidar_ns_ <= t) next_lidar_ns_ = nominalNs(++lidar_count_, suite_.lidar.model.rate_hz);
      LidarScan scan = takeFrom(lidar_pool_);
      Stopwatch sw;
      lidar_->scan(*caster_, X_WR, t, scan);
      timings_.lidar_s.push_back(sw.elapsedCpuS());
      pending_->lidar.push_back({t + suite_.lidar.latency_ns, std::move(scan)});
    }
  }
  for (std::size_t i = 0; i < cameras_.size(); ++i) {
    if (next_camera_ns_[i] > t) continue;
    const CameraInfo& info = suite_.cameras[i];
    while (next_camera_ns_[i] <= t) next_camera_ns_[i] = nominalNs(++camera_count_[i], info.rate_hz);
    CameraDepthFrame depth{static_cast<int>(i), takeFrom(depth_pool_)};
    {
      Stopwatch sw;
      cameras_[i].render(*caster_, X_WR, t, depth.image);
      timings_.depth_s.push_back(sw.elapsedCpuS());
    }
    pending_->depth.push_back({t + info.latency_ns, std::move(depth)});
    if (!detectors_.empty()) {
      DetectionFrame det;
      det.camera = static_cast<int>(i);
      Stopwatch sw;
      detectors_[i].detect(*caster_, *world_, X_WR * info.X_RC, info.max_range_m, t, det);
      timings_.detector_s.push_back(sw.elapsedCpuS());
      det.camera = static_cast<int>(i);
      pending_->detections.push_back({t + info.detector_latency_ns, std::move(det)});
    }
  }
  if (rf_ && next_aoa_ns_ <= t) {
    while (next_aoa_ns_ <= t) next_aoa_ns_ = nominalNs(++aoa_count_, suite_.aoa.rate_hz);
    const auto p_W_beacon = beaconPositionW();
    const int li = people_->leaderIndex();
    const int beacon_body = li >= 0 ? people_->states()[static_cast<std::size_t>(li)].id : -1;
    Stopwatch sw;
    AoaCycle cycle = rf_->simulateCycle(X_WR2, *p_W_beacon, beacon_body, t);
    timings_.rf_s.push_back(sw.elapsedCpuS());
    pending_->aoa.push_back({t + suite_.aoa.latency_ns, std::move(cycle)});
  }
}

void SceneSimulator::deliver(SensorFrame& frame) {
  auto drain = [this](auto& queue, auto& out) {
    while (!queue.empty() && queue.front().deliver_ns <= now_ns_) {
      out.push_back(std::move(queue.front().message));
      queue.pop_front();
    }
  };
  drain(pending_->odometry, frame.odometry);
  drain(pending_->lidar, frame.lidar);
  drain(pending_->depth, frame.depth);
  drain(pending_->detections, frame.detections);
  drain(pending_->aoa, frame.aoa);
}

GroundTruth SceneSimulator::groundTruth() {
  GroundTruth g;
  fillTruth(g);
  return g;
}

bool SceneSimulator::currentTruth(GroundTruth& truth) {
  fillTruth(truth);
  return true;
}

void SceneSimulator::fillTruth(GroundTruth& g) {
  g.t_ns = now_ns_;
  g.X_WR = robot_->X_WR();
  g.X_WO = robot_->X_WO();
  g.v_R = robot_->velocity();
  g.people.clear();
  g.leader_id = -1;
  for (const PersonState& s : people_->states()) {
    if (!s.active) continue;
    PersonTruth p;
    p.id = s.id;
    p.p_W = s.p_W;
    p.v_W = s.v_W;
    p.radius_m = s.radius_m;
    p.height_m = s.height_m;
    p.is_leader = s.is_leader;
    if (s.is_leader) g.leader_id = s.id;
    g.people.push_back(p);
  }
  const auto beacon = beaconPositionW();
  g.p_W_beacon = beacon ? *beacon : Eigen::Vector3d::Zero();
  const Clearance c = collision_->query(g.X_WR);
  g.clearance_static_m = c.static_m;
  g.clearance_people_m = c.people_m;
  g.collision_static = c.collision_static;
  g.collision_people = c.collision_people;
}

}  // namespace leash::sim

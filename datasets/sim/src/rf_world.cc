#include "leash/sim/rf_world.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "leash/core/angles.h"
#include "leash/core/error.h"
#include "leash/core/rng.h"

namespace leash::sim {
namespace {

constexpr int kScattererAttempts = 100;  // redraws of a scatterer that falls inside a static object

double amplitudeFromDb(double db) { return std::pow(10.0, db / 20.0); }

// The simulator of the scenario, with ParamErrors relative to the `aoa` section; a scene has no
// scenario walls.
RfSimulator makeSimulator(const RfScenarioParams& scenario, std::uint64_t seed) {
  if (!scenario.walls.empty())
    throw ParamError("rf.walls", "expected no walls in a scene (the world's wall boxes reflect, see "
                                       "world.walls_from_world), got " + std::to_string(scenario.walls.size()));
  try {
    return RfSimulator(scenario, seed);
  } catch (const ParamError& e) {
    throw e.prefixed("rf");
  }
}

const RfWorldParams& checkedWorld(const RfWorldParams& p) {
  try {
    p.validate();
  } catch (const ParamError& e) {
    throw e.prefixed("world");
  }
  return p;
}

// The four vertical faces of a box as reflectors (frame W), outward normals.
void addFaces(const Box& b, int object, std::complex<double> gamma, std::vector<RfReflector>& out) {
  const Eigen::Vector3d ux(b.cos_yaw, b.sin_yaw, 0.0), uy(-b.sin_yaw, b.cos_yaw, 0.0), uz = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d& h = b.half_size;
  for (const double sign : {1.0, -1.0}) {
    RfReflector fx;
    fx.center_A = b.center_W + sign * h.x() * ux;
    fx.normal_A = sign * ux;
    fx.axis_u_A = uy;
    fx.axis_v_A = uz;
    fx.half_u_m = h.y();
    fx.half_v_m = h.z();
    fx.reflection = gamma;
    fx.object = object;
    fx.id = b.id;
    out.push_back(fx);
    RfReflector fy = fx;
    fy.center_A = b.center_W + sign * h.y() * uy;
    fy.normal_A = sign * uy;
    fy.axis_u_A = ux;
    fy.half_u_m = h.x();
    out.push_back(fy);
  }
}

bool insideBox(const Box& b, const Eigen::Vector3d& p_W) {
  const Eigen::Vector3d r = p_W - b.center_W;
  const double x = b.cos_yaw * r.x() + b.sin_yaw * r.y(), y = -b.sin_yaw * r.x() + b.cos_yaw * r.y();
  return std::abs(x) <= b.half_size.x() && std::abs(y) <= b.half_size.y() && std::abs(r.z()) <= b.half_size.z();
}

bool insideCylinder(const Cylinder& c, const Eigen::Vector3d& p_W) {
  return (p_W.head<2>() - c.p_W).norm() <= c.radius_m && p_W.z() >= c.z_min_m && p_W.z() <= c.z_max_m;
}

// True if p_W lies inside the body's volume (cylinder or capsule standing on the ground).
bool insideBody(const Body& b, const Eigen::Vector3d& p_W) {
  const double rho = (p_W.head<2>() - b.p_W).norm();
  if (b.shape == BodyShape::kCylinder) return rho <= b.radius_m && p_W.z() >= 0.0 && p_W.z() <= b.height_m;
  const double z = std::clamp(p_W.z(), b.radius_m, b.height_m - b.radius_m);
  return std::hypot(rho, p_W.z() - z) <= b.radius_m;
}

}  // namespace

const params::Choices<RfScattererRegion>& rfScattererRegionChoices() {
  static const params::Choices<RfScattererRegion> choices{{RfScattererRegion::kAroundStart, "around_start"},
                                                          {RfScattererRegion::kSceneBounds, "scene_bounds"}};
  return choices;
}

void RfWorldScattererParams::validate() const {
  params::checkFields(*this);
  if (min_distance_m > max_distance_m)
    throw ParamError("min_distance_m", "expected a number <= max_distance_m (" + params::formatNumber(max_distance_m) +
                                           "), got " + params::formatNumber(min_distance_m));
  if (min_height_m > max_height_m)
    throw ParamError("min_height_m", "expected a number <= max_height_m (" + params::formatNumber(max_height_m) +
                                         "), got " + params::formatNumber(min_height_m));
}

RfWorldChannel::RfWorldChannel(const RfWorldParams& params, const RfScenarioParams& scenario, const World& world,
                               const Pose2& X_WR_start, std::uint64_t seed)
    : params_(checkedWorld(params)), world_(world), sim_(makeSimulator(scenario, seed)) {
  const RfScenarioParams& sp = sim_.params();
  array_height_m_ = sp.array.height_m;
  X_RA_ = Pose3::fromXyzRpy(params_.array_x_m, params_.array_y_m, array_height_m_, 0.0, 0.0,
                            deg2rad(sp.array.yaw_offset_deg));

  // Static geometry in W.
  const std::complex<double> wall_gamma =
      std::polar(params_.wall_reflection_magnitude, deg2rad(params_.wall_reflection_phase_deg));
  const std::complex<double> obstacle_gamma =
      std::polar(params_.obstacle_reflection_magnitude, deg2rad(params_.obstacle_reflection_phase_deg));
  const double wall_t = amplitudeFromDb(-params_.wall_transmission_loss_db);
  const double obstacle_t = amplitudeFromDb(-params_.obstacle_transmission_loss_db);
  auto interacts = [this](SemanticClass c) {
    return c == SemanticClass::kWall ? params_.walls_from_world : params_.obstacles_reflect;
  };
  const std::vector<Box>& boxes = world_.boxes();
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    const Box& b = boxes[i];
    if (!interacts(b.semantic_class)) continue;
    const bool wall = b.semantic_class == SemanticClass::kWall;
    addFaces(b, static_cast<int>(i), wall ? wall_gamma : obstacle_gamma, reflectors_W_);
    RfAttenuatingBox ab;
    ab.center_A = b.center_W;
    ab.half_size_m = b.half_size;
    ab.cos_yaw = b.cos_yaw;
    ab.sin_yaw = b.sin_yaw;
    ab.transmission = wall ? wall_t : obstacle_t;
    ab.id = b.id;
    boxes_W_.push_back(ab);
  }
  for (const Cylinder& c : world_.cylinders()) {
    if (!interacts(c.semantic_class) || c.radius_m < params_.min_column_radius_m) continue;
    RfColumn col;
    col.p_A = c.p_W;
    col.radius_m = c.radius_m;
    col.z_min_m = c.z_min_m;
    col.z_max_m = c.z_max_m;
    col.transmission = c.semantic_class == SemanticClass::kWall ? wall_t : obstacle_t;
    col.id = c.id;
    columns_W_.push_back(col);
  }
  body_transmission_ = amplitudeFromDb(-params_.person_attenuation_db);

  // World-fixed scatterers: uniform by area in the region, uniform in height, never inside a static
  // object (redrawn up to kScattererAttempts times); Rayleigh weights, uniform phases (as the scenario's).
  const RfWorldScattererParams& sc = params_.scatterers;
  Eigen::Vector2d lo, hi;
  if (sc.region == RfScattererRegion::kSceneBounds) {
    lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
    hi = -lo;
    for (const Box& b : boxes)
      for (const double sx : {-1.0, 1.0})
        for (const double sy : {-1.0, 1.0}) {
          const Eigen::Vector2d corner =
              b.center_W.head<2>() + sx * b.half_size.x() * Eigen::Vector2d(b.cos_yaw, b.sin_yaw) +
              sy * b.half_size.y() * Eigen::Vector2d(-b.sin_yaw, b.cos_yaw);
          lo = lo.cwiseMin(corner);
          hi = hi.cwiseMax(corner);
        }
    for (const Cylinder& c : world_.cylinders()) {
      lo = lo.cwiseMin(c.p_W - Eigen::Vector2d::Constant(c.radius_m));
      hi = hi.cwiseMax(c.p_W + Eigen::Vector2d::Constant(c.radius_m));
    }
    if (sc.count > 0 && !(lo.x() <= hi.x()))
      throw ParamError("world.scatterers.region",
                       "expected around_start in a world without static objects, got scene_bounds");
    lo -= Eigen::Vector2d::Constant(sc.margin_m);
    hi += Eigen::Vector2d::Constant(sc.margin_m);
  }
  const Eigen::Vector2d p_W_start = X_WA(X_WR_start).p.head<2>();
  Rng rng(seed, "rf/world_scatterers");
  double weight_sum = 0.0;
  for (int i = 0; i < sc.count; ++i) {
    Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
    for (int attempt = 0; attempt < kScattererAttempts; ++attempt) {
      if (sc.region == RfScattererRegion::kAroundStart) {
        const double rho =
            std::sqrt(rng.uniform(sc.min_distance_m * sc.min_distance_m, sc.max_distance_m * sc.max_distance_m));
        const double az = rng.uniform(0.0, kTwoPi);
        p_W.head<2>() = p_W_start + rho * Eigen::Vector2d(std::cos(az), std::sin(az));
      } else {
        p_W.x() = rng.uniform(lo.x(), hi.x());
        p_W.y() = rng.uniform(lo.y(), hi.y());
      }
      p_W.z() = rng.uniform(sc.min_height_m, sc.max_height_m);
      bool inside = false;
      for (const Box& b : boxes) inside = inside || insideBox(b, p_W);
      for (const Cylinder& c : world_.cylinders()) inside = inside || insideCylinder(c, p_W);
      if (!inside) break;
    }
    p_WS_.push_back(p_W);
    const double w = std::norm(rng.complexNormal(1.0));
    scatter_weight_.push_back(w);
    scatter_phase_.push_back(rng.uniform(-kPi, kPi));
    weight_sum += w;
  }
  for (double& w : scatter_weight_) w = weight_sum > 0 ? w / weight_sum : 0.0;
}

Pose3 RfWorldChannel::X_WA(const Pose2& X_WR) const { return X_WR.toPose3() * X_RA_; }

Eigen::Vector3d RfWorldChannel::beaconInArrayFrame(const Pose2& X_WR, const Eigen::Vector3d& p_W_beacon) const {
  return X_WA(X_WR).inverse() * p_W_beacon;
}

double RfWorldChannel::trueBearingRad(const Pose2& X_WR, const Eigen::Vector3d& p_W_beacon) const {
  const Eigen::Vector3d p_AB = beaconInArrayFrame(X_WR, p_W_beacon);
  return wrapToPi(std::atan2(p_AB.y(), p_AB.x()));
}

double RfWorldChannel::trueElevationRad(const Pose2& X_WR, const Eigen::Vector3d& p_W_beacon) const {
  const Eigen::Vector3d p_AB = beaconInArrayFrame(X_WR, p_W_beacon);
  return std::atan2(p_AB.z(), p_AB.head<2>().norm());
}

void RfWorldChannel::prepare(const Pose2& X_WR, const Eigen::Vector3d& p_W_beacon, int beacon_body_id) {
  const std::vector<Body>& bodies = world_.bodies();
  int carrier = -1;
  if (beacon_body_id >= 0) {
    for (std::size_t i = 0; i < bodies.size() && carrier < 0; ++i)
      if (bodies[i].id == beacon_body_id) carrier = static_cast<int>(i);
    if (carrier < 0)
      throw std::invalid_argument("RfWorldChannel: no body with id " + std::to_string(beacon_body_id) +
                                  " carries the beacon");
    if (!insideBody(bodies[static_cast<std::size_t>(carrier)], p_W_beacon)) carrier = -1;  // it blocks like any body
  }
  const Pose3 X_AW = X_WA(X_WR).inverse();
  const Eigen::Matrix3d& R_AW = X_AW.R;
  const double yaw_AW = -(X_WR.yaw + deg2rad(sim_.params().array.yaw_offset_deg));
  const double c_AW = std::cos(yaw_AW), s_AW = std::sin(yaw_AW);

  RfEnvironment& env = env_;
  env.ground = world_.hasGround();
  env.bodies_block_reflections = params_.people_block_reflections;
  env.scatterer_power_db = params_.scatterers.power_db;
  env.reflectors.resize(reflectors_W_.size());
  for (std::size_t i = 0; i < reflectors_W_.size(); ++i) {
    const RfReflector& w = reflectors_W_[i];
    RfReflector& a = env.reflectors[i];
    a = w;
    a.center_A = X_AW * w.center_A;
    a.normal_A = R_AW * w.normal_A;
    a.axis_u_A = R_AW * w.axis_u_A;
    a.axis_v_A = R_AW * w.axis_v_A;
  }
  env.boxes.resize(boxes_W_.size());
  for (std::size_t i = 0; i < boxes_W_.size(); ++i) {
    const RfAttenuatingBox& w = boxes_W_[i];
    RfAttenuatingBox& a = env.boxes[i];
    a = w;
    a.center_A = X_AW * w.center_A;
    a.cos_yaw = c_AW * w.cos_yaw - s_AW * w.sin_yaw;  // yaw_A = yaw_W + yaw_AW
    a.sin_yaw = s_AW * w.cos_yaw + c_AW * w.sin_yaw;
  }
  auto toA = [&X_AW, this](const RfColumn& w) {
    RfColumn a = w;
    a.p_A = (X_AW * Eigen::Vector3d(w.p_A.x(), w.p_A.y(), 0.0)).head<2>();
    a.z_min_m = w.z_min_m - array_height_m_;
    a.z_max_m = w.z_max_m - array_height_m_;
    return a;
  };
  env.columns.resize(columns_W_.size());
  for (std::size_t i = 0; i < columns_W_.size(); ++i) env.columns[i] = toA(columns_W_[i]);
  env.bodies.clear();
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    if (static_cast<int>(i) == carrier) continue;
    const Body& b = bodies[i];
    RfColumn w;
    w.p_A = b.p_W;
    w.radius_m = b.radius_m;
    w.z_min_m = 0.0;
    w.z_max_m = b.height_m;
    w.capsule = b.shape == BodyShape::kCapsule;
    w.transmission = body_transmission_;
    w.id = b.id;
    env.bodies.push_back(toA(w));
  }
  env.scatterers.resize(p_WS_.size());
  for (std::size_t i = 0; i < p_WS_.size(); ++i) {
    env.scatterers[i].p_A = X_AW * p_WS_[i];
    env.scatterers[i].weight = scatter_weight_[i];
    env.scatterers[i].phase_rad = scatter_phase_[i];
  }
  sim_.setEnvironment(env);
  last_p_AB_ = X_AW * p_W_beacon;
  has_last_ = true;
}

AoaCycle RfWorldChannel::simulateCycle(const Pose2& X_WR, const Eigen::Vector3d& p_W_beacon, int beacon_body_id,
                                       TimeNs t_ns) {
  prepare(X_WR, p_W_beacon, beacon_body_id);
  return sim_.simulateCycle(last_p_AB_, t_ns);
}

std::vector<std::complex<double>> RfWorldChannel::channelGains(const Pose2& X_WR, const Eigen::Vector3d& p_W_beacon,
                                                               int beacon_body_id) {
  prepare(X_WR, p_W_beacon, beacon_body_id);
  return sim_.channelGains(last_p_AB_);
}

AoaSensorInfo RfWorldChannel::info(double rate_hz, TimeNs latency_ns) const {
  const TdmSchedule schedule = sim_.schedule();
  const double fs = sim_.params().receiver.sample_rate_hz;
  const double cycle_s = schedule.cycleSamples() / fs;
  if (!(rate_hz > 0.0))
    throw std::invalid_argument("RfWorldChannel::info: expected rate_hz > 0, got " + params::formatNumber(rate_hz));
  if (rate_hz * cycle_s > 1.0)
    throw std::invalid_argument("RfWorldChannel::info: expected rate_hz <= 1 / cycle duration (" +
                                params::formatNumber(1.0 / cycle_s) + " Hz), got " + params::formatNumber(rate_hz));
  if (latency_ns < 0)
    throw std::invalid_argument("RfWorldChannel::info: expected latency_ns >= 0, got " + std::to_string(latency_ns));
  AoaSensorInfo info;
  info.geometry = sim_.nominalGeometry();
  info.schedule = schedule;
  info.X_RA = X_RA_;
  info.rate_hz = rate_hz;
  info.sample_rate_hz = fs;
  info.center_frequency_hz = sim_.carrierFrequencyHz();
  info.carrier_frequency_hz = sim_.params().beacon.frequency_hz;
  info.latency_ns = latency_ns;
  return info;
}

const RfEnvironment& RfWorldChannel::lastEnvironment() const {
  if (!has_last_) throw std::logic_error("RfWorldChannel::lastEnvironment: no cycle simulated yet");
  return env_;
}

std::vector<RfPath> RfWorldChannel::lastPaths(int element) const {
  if (!has_last_) throw std::logic_error("RfWorldChannel::lastPaths: no cycle simulated yet");
  return sim_.propagationPaths(last_p_AB_, element);
}

int RfWorldChannel::lastDirectPathBodies() const {
  if (!has_last_) throw std::logic_error("RfWorldChannel::lastDirectPathBodies: no cycle simulated yet");
  for (const RfPath& p : sim_.propagationPaths(last_p_AB_, sim_.trueGeometry().reference_element))
    if (p.kind == RfPathKind::kDirect) return p.bodies_crossed;
  return 0;
}

}  // namespace leash::sim

#include "leash/experiments/observers.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>

#include "leash/core/angles.h"
#include "leash/core/error.h"

namespace leash::experiments {
namespace {

std::ofstream openCsv(const std::string& path, const char* header) {
  std::ofstream out(path);
  if (!out) throw InputError(path + ": cannot create the file");
  out << header << "\n";
  return out;
}

// "%.4f", or empty for a missing value.
std::string csvNumber(double x, bool present = true) {
  if (!present || !std::isfinite(x)) return "";
  char b[32];
  std::snprintf(b, sizeof b, "%.4f", x);
  return b;
}

const PersonTruth* leaderOf(const GroundTruth* truth) {
  if (!truth) return nullptr;
  for (const auto& p : truth->people)
    if (p.is_leader) return &p;
  return nullptr;
}

}  // namespace

std::size_t pipelineHistorySteps(const SensorSuite& suite, TimeNs step_ns, const pipeline::PipelineRates& rates) {
  const double slowest_hz = std::min(rates.tracker_hz, rates.planner_hz);
  const auto period_steps = static_cast<std::size_t>(std::ceil(1e9 / slowest_hz / static_cast<double>(step_ns)));
  return metrics::SceneStatistics::historyStepsFor(suite, step_ns) + period_steps;
}

metrics::TrackerUpdate trackerUpdateInW(const tracking::LeaderEstimate& e, const Pose2& X_WO) {
  metrics::TrackerUpdate u;
  u.t_ns = e.t_ns;
  u.locked = e.state == tracking::TrackState::kLocked;
  u.has_position = e.has_position;
  if (!e.has_position) return u;
  const double c = std::cos(X_WO.yaw), s = std::sin(X_WO.yaw);
  Eigen::Matrix2d R;
  R << c, -s, s, c;
  Eigen::Matrix4d T = Eigen::Matrix4d::Zero();
  T.topLeftCorner<2, 2>() = R;
  T.bottomRightCorner<2, 2>() = R;
  u.p_W = X_WO * e.p_OL;
  u.v_W = R * e.v_OL;
  u.P_W = T * e.P * T.transpose();
  return u;
}

void FollowStatisticsObserver::onStep(const StepRecord& step) {
  if (step.truth) stats_.addStep(*step.truth, step.step_s);
  for (const auto& b : step.pipeline.bearings()) stats_.addBearing(b.t_ns, b.valid, b.used_A_rad);
}

TrajectoryLog::TrajectoryLog(const std::string& path, std::int64_t every_steps)
    : out_(openCsv(path, "t_s,robot_x_m,robot_y_m,robot_yaw_rad,leader_x_m,leader_y_m,clearance_static_m,"
                         "clearance_people_m")),
      every_(std::max<std::int64_t>(1, every_steps)) {}

void TrajectoryLog::onStep(const StepRecord& step) {
  if (!step.truth || step.index % every_ != 0) return;
  const GroundTruth& g = *step.truth;
  const PersonTruth* leader = leaderOf(step.truth);
  char line[256];
  std::snprintf(line, sizeof line, "%.3f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f\n", nsToSeconds(g.t_ns), g.X_WR.x, g.X_WR.y,
                g.X_WR.yaw, leader ? leader->p_W.x() : NAN, leader ? leader->p_W.y() : NAN, g.clearance_static_m,
                g.clearance_people_m);
  out_ << line;
}

PeopleLog::PeopleLog(const std::string& path, std::int64_t every_steps)
    : out_(openCsv(path, "t_s,id,x_m,y_m,radius_m,leader")), every_(std::max<std::int64_t>(1, every_steps)) {}

void PeopleLog::onStep(const StepRecord& step) {
  if (!step.truth || step.index % every_ != 0) return;
  const GroundTruth& g = *step.truth;
  for (const PersonTruth& person : g.people) {
    char line[160];
    std::snprintf(line, sizeof line, "%.3f,%d,%.4f,%.4f,%.3f,%d\n", nsToSeconds(g.t_ns), person.id, person.p_W.x(),
                  person.p_W.y(), person.radius_m, person.is_leader ? 1 : 0);
    out_ << line;
  }
}

TrackLog::TrackLog(double update_period_s, const std::string& path)
    : segments_(update_period_s), write_(!path.empty()) {
  if (write_) out_ = openCsv(path, "t_s,track_id,x_m,y_m,vx_mps,vy_mps");
}

void TrackLog::onStep(const StepRecord& step) {
  if (!step.pipeline.trackerRan()) return;
  const tracking::LeaderEstimate& e = step.pipeline.estimate();
  const int id = segments_.addUpdate(e.state == tracking::TrackState::kLocked, e.has_position, e.p_OL);
  if (!write_ || id < 0) return;
  char line[160];
  std::snprintf(line, sizeof line, "%.4f,%d,%.4f,%.4f,%.4f,%.4f\n", nsToSeconds(e.t_ns), id, e.p_OL.x(), e.p_OL.y(),
                e.v_OL.x(), e.v_OL.y());
  out_ << line;
}

ScanPointsLog::ScanPointsLog(const std::string& path, const SensorSuite& suite, double period_s)
    : out_(openCsv(path, "t_s,x_m,y_m")), X_RL_(suite.lidar.X_RL), period_ns_(secondsToNs(period_s)) {}

void ScanPointsLog::onStep(const StepRecord& step) {
  std::size_t next_odometry = 0;
  for (const LidarScan& scan : step.frame.lidar) {
    while (next_odometry < step.frame.odometry.size() && step.frame.odometry[next_odometry].t_ns <= scan.t_ns)
      odometry_ = step.frame.odometry[next_odometry++];
    if (last_ns_ && scan.t_ns - *last_ns_ < period_ns_) continue;
    last_ns_ = scan.t_ns;
    const Pose3 X_OL = (odometry_ ? odometry_->X_OR.toPose3() : Pose3::identity()) * X_RL_;
    char line[96];
    for (const LidarPoint& pt : scan.points) {
      if (!pt.valid || !std::isfinite(pt.x) || !std::isfinite(pt.y) || !std::isfinite(pt.z)) continue;
      const Eigen::Vector3d q = X_OL * Eigen::Vector3d(pt.x, pt.y, pt.z);
      std::snprintf(line, sizeof line, "%.4f,%.4f,%.4f\n", nsToSeconds(scan.t_ns), q.x(), q.y());
      out_ << line;
    }
  }
  for (; next_odometry < step.frame.odometry.size(); ++next_odometry) odometry_ = step.frame.odometry[next_odometry];
}

EstimateLog::EstimateLog(const std::string& dir, const SensorSuite& suite, std::size_t history_steps,
                         double identity_radius_m)
    : estimates_(openCsv(dir + "/estimates.csv",
                         "t_s,state,has_position,est_x_m,est_y_m,est_vx_mps,est_vy_mps,true_x_m,true_y_m,goal_valid,"
                         "goal_x_m,goal_y_m,cmd_vx_mps,cmd_vy_mps,cmd_yaw_rate_radps,tracker_ran,leader_id,on_id,"
                         "error_m")),
      bearings_(openCsv(dir + "/aoa_bearings.csv", "t_s,valid,raw_deg,used_deg,true_deg,error_deg,more_deg")),
      X_RA_(suite.aoa.X_RA),
      identity_radius_m_(identity_radius_m),
      history_(history_steps) {}

void EstimateLog::onStep(const StepRecord& step) {
  if (step.truth) history_.add(*step.truth);
  const pipeline::Pipeline& p = step.pipeline;
  for (const auto& b : p.bearings()) {
    double true_rad = NAN;
    if (const GroundTruth* at = history_.at(b.t_ns))
      if (const auto bearing = metrics::beaconBearingA(*at, X_RA_)) true_rad = *bearing;
    const bool scored = std::isfinite(true_rad) && b.valid;
    bearings_ << csvNumber(nsToSeconds(b.t_ns)) << "," << (b.valid ? 1 : 0) << "," << csvNumber(rad2deg(b.raw_A_rad), b.valid) << ","
              << csvNumber(rad2deg(b.used_A_rad), b.valid) << "," << csvNumber(rad2deg(true_rad)) << ","
              << csvNumber(scored ? rad2deg(angleDiff(b.used_A_rad, true_rad)) : NAN) << ",";
    for (std::size_t k = 0; k < b.more_A_rad.size(); ++k) bearings_ << (k ? ";" : "") << csvNumber(rad2deg(b.more_A_rad[k]));
    bearings_ << "\n";
  }
  if (!p.trackerRan() && !p.plannerRan()) return;
  const auto& e = p.estimate();
  const auto& goal = p.goal();
  const auto& cmd = p.command();
  const PersonTruth* leader = leaderOf(step.truth);
  Eigen::Vector2d est_W(NAN, NAN), goal_W(NAN, NAN);
  std::optional<int> on_id;
  if (step.truth) {
    if (e.has_position) {
      est_W = step.truth->X_WO * e.p_OL;
      on_id = metrics::personOn(est_W, *step.truth, identity_radius_m_);
    }
    if (goal.valid) goal_W = step.truth->X_WO * goal.p_OG;
  }
  estimates_ << csvNumber(nsToSeconds(step.frame.t_ns)) << "," << tracking::toString(e.state) << ","
             << (e.has_position ? 1 : 0) << "," << csvNumber(est_W.x()) << "," << csvNumber(est_W.y()) << ","
             << csvNumber(e.v_OL.x(), e.has_position) << "," << csvNumber(e.v_OL.y(), e.has_position) << ","
             << csvNumber(leader ? leader->p_W.x() : NAN) << "," << csvNumber(leader ? leader->p_W.y() : NAN) << ","
             << (goal.valid ? 1 : 0) << "," << csvNumber(goal_W.x()) << "," << csvNumber(goal_W.y()) << "," << csvNumber(cmd.vx_mps)
             << "," << csvNumber(cmd.vy_mps) << "," << csvNumber(cmd.yaw_rate_radps) << "," << (p.trackerRan() ? 1 : 0) << ","
             << (leader ? std::to_string(leader->id) : "") << "," << (on_id ? std::to_string(*on_id) : "") << ","
             << csvNumber(leader && e.has_position ? (est_W - leader->p_W).norm() : NAN) << "\n";
}

PlannerLog::PlannerLog(const std::string& dir, double cells_period_s)
    : log_(openCsv(dir + "/planner_log.csv",
                   "t_s,robot_x_m,robot_y_m,robot_yaw_rad,planned,goal_x_m,goal_y_m,a_goal_x,a_goal_y,a_static_x,"
                   "a_static_y,a_people_x,a_people_y,a_total_x,a_total_y,cells,cells_active,people_boxes,guard_conditions,"
                   "guard_dvx_mps,guard_dvy_mps,guard_dyaw_radps")),
      cells_(openCsv(dir + "/planner_cells.csv", "t_s,x_m,y_m,z_m,size_m")),
      people_(openCsv(dir + "/planner_people.csv", "t_s,x_m,y_m,half_x_m,half_y_m,capture_t_s,source,leader,vx_mps,vy_mps")),
      cells_period_ns_(std::max<TimeNs>(1, secondsToNs(cells_period_s))) {}

void PlannerLog::onStep(const StepRecord& step) {
  const pipeline::Pipeline& p = step.pipeline;
  if (!step.truth || !p.plannerRan() || !p.planner()) return;
  const TimeNs t = step.frame.t_ns;
  const bool with_cells = first_ || t >= next_cells_ns_;
  first_ = false;
  if (!p.planner()->lastTrace(trace_, with_cells)) return;
  const Pose2& X_WO = step.truth->X_WO;
  const Pose2 rotation{0.0, 0.0, X_WO.yaw};
  const auto dir = [&](const Eigen::Vector2d& a_O) { return rotation * a_O; };
  const Eigen::Vector2d goal = X_WO * trace_.p_OG;
  const Eigen::Vector2d ag = dir(trace_.a_goal), as = dir(trace_.a_static), ap = dir(trace_.a_people),
                        at = dir(trace_.a_total), guard_v = dir(trace_.guard_change.head<2>());
  const Pose2& X = step.truth->X_WR;
  log_ << csvNumber(nsToSeconds(t)) << "," << csvNumber(X.x) << "," << csvNumber(X.y) << "," << csvNumber(X.yaw) << ","
       << (trace_.planned ? 1 : 0) << "," << csvNumber(goal.x(), trace_.planned) << "," << csvNumber(goal.y(), trace_.planned)
       << "," << csvNumber(ag.x()) << "," << csvNumber(ag.y()) << "," << csvNumber(as.x()) << "," << csvNumber(as.y()) << "," << csvNumber(ap.x())
       << "," << csvNumber(ap.y()) << "," << csvNumber(at.x()) << "," << csvNumber(at.y()) << "," << p.planner()->obstacleCellsUsed() << ","
       << trace_.cells_active << "," << trace_.people_boxes << "," << trace_.guard_conditions << ","
       << csvNumber(guard_v.x()) << "," << csvNumber(guard_v.y()) << "," << csvNumber(trace_.guard_change.z()) << "\n";
  for (const navigation::TracedPerson& b : trace_.people) {
    const Eigen::Vector2d c_W = X_WO * b.center;
    const Eigen::Vector2d v_W = dir(b.v_O);
    people_ << csvNumber(nsToSeconds(t)) << "," << csvNumber(c_W.x()) << "," << csvNumber(c_W.y()) << ","
            << csvNumber(b.half_extents.x()) << "," << csvNumber(b.half_extents.y()) << "," << csvNumber(nsToSeconds(b.t_ns))
            << "," << navigation::toString(b.source) << "," << (b.leader ? 1 : 0) << "," << csvNumber(v_W.x()) << ","
            << csvNumber(v_W.y()) << "\n";
  }
  if (!with_cells) return;
  next_cells_ns_ = t + cells_period_ns_;
  for (const navigation::Obstacle& c : trace_.cells) {
    const Eigen::Vector2d c_W = X_WO * Eigen::Vector2d(c.center.x(), c.center.y());
    cells_ << csvNumber(nsToSeconds(t)) << "," << csvNumber(c_W.x()) << "," << csvNumber(c_W.y()) << "," << csvNumber(c.center.z()) << ","
           << csvNumber(c.size_m) << "\n";
  }
}

void EpisodeRecorder::onStep(const StepRecord& step) {
  if (keep_depth_ || step.frame.depth.empty()) {
    writer_.write(step.command, step.frame, step.truth);
    return;
  }
  without_depth_ = step.frame;
  without_depth_.depth.clear();
  writer_.write(step.command, without_depth_, step.truth);
}

}  // namespace leash::experiments

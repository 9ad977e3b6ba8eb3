#include "leash/tracking/fusion_tracker.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <Eigen/Dense>

#include "leash/core/angles.h"
#include "leash/core/error.h"

namespace leash::tracking {

using perception::Cloud;

void FusionTrackerParams::validate() const {
  params::checkFields(*this);
  if (!(init_min_gap_s < init_max_gap_s))
    throw ParamError("init_max_gap_s", "expected a number > init_min_gap_s = " + params::formatNumber(init_min_gap_s) +
                                           ", got " + params::formatNumber(init_max_gap_s));
  if (!(association_radius_m <= max_association_radius_m))
    throw ParamError("max_association_radius_m", "expected a number >= association_radius_m = " +
                                                     params::formatNumber(association_radius_m) + ", got " +
                                                     params::formatNumber(max_association_radius_m));
}

void PaperCandidatesTrackerParams::validate() const {
  FusionTrackerParams::validate();
  params::checkFields(*this);
}

std::optional<CandidateBoxChoice> selectBoxByCandidates(const DetectionFrame& frame, const SensorSuite& suite,
                                                        const std::vector<GateBearing>& bearings, double gate_rad,
                                                        double min_score, double penalty_rad) {
  std::optional<CandidateBoxChoice> best;
  if (frame.camera < 0 || static_cast<std::size_t>(frame.camera) >= suite.cameras.size()) return best;
  const CameraInfo& cam = suite.cameras[static_cast<std::size_t>(frame.camera)];
  for (std::size_t d = 0; d < frame.detections.size(); ++d) {
    const Detection2D& box = frame.detections[d];
    if (!perception::validBox(box) || box.score < min_score) continue;
    const perception::BoxBearing b = perception::boxBearing(box, cam);
    for (std::size_t k = 0; k < bearings.size(); ++k) {
      const GateBearing& g = bearings[k];
      if (!std::isfinite(g.bearing_R_rad) || perception::angleToBox(b, g.bearing_R_rad) > gate_rad) continue;
      const double score =
          std::abs(angleDiff(g.bearing_R_rad, b.centre_rad)) + penalty_rad * (1.0 - std::clamp(g.relative_power, 0.0, 1.0));
      if (!best || score < best->score_rad) best = CandidateBoxChoice{d, k, score};
    }
  }
  return best;
}

namespace {

constexpr std::size_t kMaxScans = 8;
const TimeNs kScanSpanNs = secondsToNs(0.6);
const TimeNs kBoxSpanNs = secondsToNs(0.6);
const TimeNs kEvidenceSpanNs = secondsToNs(0.2);  // detection frames this close to a bearing are compared with it

Cloud subsample(Cloud points, int max_points) {
  const std::size_t n = points.size(), m = static_cast<std::size_t>(max_points);
  if (n <= m) return points;
  Cloud out;
  out.reserve(m);
  for (std::size_t k = 0; k < m; ++k) out.push_back(points[k * n / m]);
  return out;
}

double yawOf(const Eigen::Matrix3d& R) { return std::atan2(R(1, 0), R(0, 0)); }

}  // namespace

FusionTracker::FusionTracker(const FusionTrackerParams& params, const SensorSuite& suite,
                             std::unique_ptr<aoa::Estimator> estimator)
    : FusionTracker(params, CandidateUse{}, suite, std::move(estimator)) {}

FusionTracker::FusionTracker(const PaperCandidatesTrackerParams& params, const SensorSuite& suite,
                             std::unique_ptr<aoa::Estimator> estimator)
    : FusionTracker((params.validate(), static_cast<const FusionTrackerParams&>(params)),
                    CandidateUse{params.max_candidates, params.min_relative_power, deg2rad(params.candidate_penalty_deg),
                                 params.later_agreement_resets, params.lidar_walls, params.wall_range_margin_m,
                                 params.walls},
                    suite, std::move(estimator)) {}

FusionTracker::FusionTracker(const FusionTrackerParams& params, const CandidateUse& use, const SensorSuite& suite,
                             std::unique_ptr<aoa::Estimator> estimator)
    : p_(params), suite_(suite), estimator_(std::move(estimator)), median_(params.median_window), use_(use) {
  p_.validate();
  if (suite_.has_aoa && !estimator_) throw std::invalid_argument("FusionTracker: no AoA estimator");
  filter_.setCoast(p_.coast_stop_after_s, p_.coast_velocity_tau_s);
}

bool FusionTracker::useAoa() const { return suite_.has_aoa && estimator_ && (p_.aoa_after_first_lock || !ever_locked_); }

const Cloud& FusionTracker::cloudOf(const ScanEntry& e) const {
  if (!e.cloud) e.cloud = std::make_shared<Cloud>(perception::scanInFrame(*e.scan, e.X_OL));
  return *e.cloud;
}

const std::vector<GateBearing>& FusionTracker::bearingsAt(TimeNs t_ns) {
  bearings_R_.clear();
  if (bearings_O_.empty() || std::abs(nsToSeconds(t_ns - bearing_t_ns_)) > p_.aoa_max_age_s) return bearings_R_;
  const auto X_OR = poses_.at(t_ns);
  const double yaw = X_OR ? X_OR->yaw : 0.0;
  for (const GateBearing& g : bearings_O_) bearings_R_.push_back({wrapToPi(g.bearing_R_rad - yaw), g.relative_power});
  return bearings_R_;
}

std::optional<perception::LeaderHypothesis> FusionTracker::hypothesisOf(const DetectionFrame& frame, bool reacquire) {
  if (frame.camera < 0 || static_cast<std::size_t>(frame.camera) >= suite_.cameras.size()) return std::nullopt;
  const CameraInfo& cam = suite_.cameras[static_cast<std::size_t>(frame.camera)];
  // The box: gated by the bearing while the AoA is in use, else the nearest person (when allowed).
  const std::vector<GateBearing>* bearings = nullptr;
  bool nearest = false;
  if (useAoa()) {
    if (!bearingsAt(frame.t_ns).empty()) bearings = &bearings_R_;
    if (!bearings) {
      if (!p_.select_without_aoa && !reacquire) return std::nullopt;
      nearest = true;
    }
  } else {
    nearest = ever_locked_ || p_.select_without_aoa || reacquire;
    if (!nearest) return std::nullopt;
  }
  const ScanEntry* best = scanNear(frame.t_ns);
  if (!best) return std::nullopt;
  const auto X_OR = poses_.at(frame.t_ns);
  const Pose3 X_OC = (X_OR ? X_OR->toPose3() : Pose3::identity()) * cam.X_RC;
  const Cloud& cloud = cloudOf(*best);
  const Eigen::Vector3d lidar_O = best->X_OL.p;
  std::optional<perception::LeaderHypothesis> h;
  if (!nearest && !reacquire) {
    const auto choice = selectBoxByCandidates(frame, suite_, *bearings, deg2rad(p_.gate_deg), p_.min_box_score,
                                              use_.penalty_rad);
    if (!choice) return std::nullopt;
    const Detection2D& chosen = frame.detections[choice->detection];
    const perception::BoxBearing cb = perception::boxBearing(chosen, cam);
    if (perception::angleToBox(cb, (*bearings)[choice->candidate].bearing_R_rad) > deg2rad(p_.select_margin_deg))
      return std::nullopt;
    if (p_.select_wait_overlap)
      for (const Detection2D& d : frame.detections)
        if (&d != &chosen && perception::validBox(d) && d.score >= p_.min_box_score && d.u_min <= chosen.u_max &&
            chosen.u_min <= d.u_max)
          return std::nullopt;
    h = perception::hypothesisFromBox(cloud, best->t_ns, lidar_O, X_OC, cam.intrinsics,
                                      frame.detections[choice->detection], p_.selection);
    if (h && choice->candidate > 0) ++stats_.later_candidate_selections;
  } else {
    double best_score = 0.0;
    for (const Detection2D& box : frame.detections) {
      if (!perception::validBox(box) || box.score < p_.min_box_score) continue;
      if (bearings) {
        const perception::BoxBearing bb = perception::boxBearing(box, cam);
        const bool gated = std::any_of(bearings->begin(), bearings->end(), [&](const GateBearing& g) {
          return perception::angleToBox(bb, g.bearing_R_rad) <= deg2rad(p_.gate_deg);
        });
        if (!gated) continue;
      }
      // Selecting: the box's first mass, nearest wins; re-acquiring: any mass (the first may be the
      // occluder), smallest NIS wins.
      auto masses = perception::hypothesesFromBox(cloud, best->t_ns, lidar_O, X_OC, cam.intrinsics, box, p_.selection);
      if (!reacquire && masses.size() > 1) masses.resize(1);
      for (auto& c : masses) {
        double score = c.range_m;
        if (reacquire) {
          Eigen::Vector4d x;
          Eigen::Matrix4d P;
          filter_.predicted(c.t_ns, p_.accel_psd, x, P);
          const Eigen::Vector2d nu = c.p_O - x.head<2>();
          const Eigen::Matrix2d S =
              P.topLeftCorner<2, 2>() + p_.measurement_std_m * p_.measurement_std_m * Eigen::Matrix2d::Identity();
          score = nu.dot(S.inverse() * nu);
        }
        if (!h || score < best_score) {
          h = std::move(c);
          best_score = score;
        }
      }
    }
  }
  if (h) ++stats_.hypotheses;
  return h;
}

void FusionTracker::tryReacquire(const DetectionFrame& frame) {
  if (auto h = hypothesisOf(frame, true)) reacquireWith(std::move(*h));
}

void FusionTracker::reacquireWith(perception::LeaderHypothesis h) {
  if (h.t_ns < filter_.time()) return;
  Eigen::Vector4d x;
  Eigen::Matrix4d P;
  filter_.predicted(h.t_ns, p_.accel_psd, x, P);
  if ((h.p_O - x.head<2>()).norm() > p_.reacquire_max_distance_m) return;
  filter_.predict(h.t_ns, p_.accel_psd);
  if (filter_.nis(h.p_O, p_.measurement_std_m) > p_.nis_gate) return;
  filter_.update(h.p_O, p_.measurement_std_m);
  points_ = subsample(std::move(h.points_O), p_.max_leader_points);
  last_measured_ns_ = h.t_ns;
  last_measured_p_ = filter_.x().head<2>();
  ++stats_.reacquired;
}

namespace {

// Share of the points of `mass` (evenly subsampled to 64) that are not within r of `other` (the other
// hypothesis's mass) but within r of a point of `scan` above `ground_m` [0, 1].
double occupiedShare(const Cloud& mass, const Cloud& other, const Cloud& scan, double r_m, double ground_m) {
  if (mass.empty()) return 0.0;
  const float r = static_cast<float>(r_m), r2 = r * r;
  Eigen::Vector3f lo = mass.front(), hi = mass.front();
  for (const Eigen::Vector3f& q : mass) {
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  lo.array() -= r;
  hi.array() += r;
  Cloud near;
  for (const Eigen::Vector3f& q : scan)
    if (q.z() >= static_cast<float>(ground_m) && (q.array() >= lo.array()).all() && (q.array() <= hi.array()).all())
      near.push_back(q);
  const Cloud a = subsample(mass, 64), b = subsample(other, 64);
  const auto within = [&](const Eigen::Vector3f& q, const Cloud& set) {
    return std::any_of(set.begin(), set.end(), [&](const Eigen::Vector3f& s) { return (s - q).squaredNorm() <= r2; });
  };
  std::size_t occupied = 0;
  for (const Eigen::Vector3f& q : a)
    if (!within(q, b) && within(q, near)) ++occupied;
  return static_cast<double>(occupied) / static_cast<double>(a.size());
}

}  // namespace

const FusionTracker::ScanEntry* FusionTracker::scanNear(TimeNs t_ns) const {
  const ScanEntry* best = nullptr;
  for (const ScanEntry& e : scans_) {
    const double dt = std::abs(nsToSeconds(e.t_ns - t_ns));
    if (dt <= p_.max_box_scan_dt_s && (!best || dt < std::abs(nsToSeconds(best->t_ns - t_ns)))) best = &e;
  }
  return best;
}

bool FusionTracker::twoPeople(const perception::LeaderHypothesis& first, const Cloud* first_scan,
                              const perception::LeaderHypothesis& second) const {
  if ((second.p_O - first.p_O).norm() <= p_.init_position_tol_m || !first_scan) return false;
  const ScanEntry* entry = nullptr;
  for (const ScanEntry& e : scans_)
    if (e.t_ns == second.t_ns) entry = &e;
  if (!entry) return false;
  const double r = p_.init_occupied_radius_m, ground = p_.selection.ground_band_m;
  // The first body still standing in the second's scan, or the second body already there in the first's.
  return occupiedShare(first.points_O, second.points_O, cloudOf(*entry), r, ground) > p_.init_max_occupied_share ||
         occupiedShare(second.points_O, first.points_O, *first_scan, r, ground) > p_.init_max_occupied_share;
}

std::vector<perception::LeaderHypothesis> FusionTracker::scanHypotheses(const ScanEntry& entry, bool reacquire) {
  // Gated by the bearing candidates while the AoA is in use (score: the candidates' gate score, as for
  // boxes), else the nearest person.
  const std::vector<GateBearing>* bearings = nullptr;
  if (useAoa()) {
    if (!bearingsAt(entry.t_ns).empty()) bearings = &bearings_R_;
    if (!bearings && !p_.select_without_aoa && !reacquire) return {};
  }
  const auto X_OR = poses_.at(entry.t_ns);
  const Pose2 X_RO = X_OR ? X_OR->inverse() : Pose2{};
  std::vector<std::pair<double, perception::LeaderHypothesis>> scored;
  for (const perception::PlanarPerson& person : perception::extractPlanarPeople(*entry.scan, p_.scan_people)) {
    perception::LeaderHypothesis h;
    h.t_ns = entry.t_ns;
    h.p_O = (entry.X_OL * Eigen::Vector3d(person.centre_L.x(), person.centre_L.y(), 0.0)).head<2>();
    h.range_m = person.range_m;
    h.points_O.reserve(person.points.size());
    for (int i : person.points) {
      const LidarPoint& pt = entry.scan->points[static_cast<std::size_t>(i)];
      h.points_O.push_back((entry.X_OL * Eigen::Vector3d(pt.x, pt.y, pt.z)).cast<float>());
    }
    double score = h.range_m;
    if (bearings) {
      const Eigen::Vector2d d = X_RO * h.p_O - suite_.aoa.X_RA.p.head<2>();
      const double to = std::atan2(d.y(), d.x());
      score = std::numeric_limits<double>::infinity();
      for (const GateBearing& g : *bearings) {
        const double off = std::abs(angleDiff(g.bearing_R_rad, to));
        if (off <= deg2rad(p_.gate_deg)) score = std::min(score, off + use_.penalty_rad * (1.0 - g.relative_power));
      }
      if (!std::isfinite(score)) continue;
    }
    scored.emplace_back(score, std::move(h));
  }
  std::stable_sort(scored.begin(), scored.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<perception::LeaderHypothesis> out;
  out.reserve(scored.size());
  for (auto& [score, h] : scored) out.push_back(std::move(h));
  stats_.hypotheses += static_cast<int>(out.size());
  return out;
}

bool FusionTracker::consistentPair(const perception::LeaderHypothesis& a, const perception::LeaderHypothesis& b) const {
  const double dt = nsToSeconds(b.t_ns - a.t_ns);
  const double d = (b.p_O - a.p_O).norm();
  return dt >= p_.init_min_gap_s && dt <= p_.init_max_gap_s &&
         d <= p_.init_position_tol_m + p_.init_max_speed_mps * dt && d >= p_.init_min_speed_mps * dt;
}

void FusionTracker::startTrack(const perception::LeaderHypothesis& first, perception::LeaderHypothesis second) {
  filter_.initFromPair(first.p_O, first.t_ns, second.p_O, second.t_ns, p_.measurement_std_m, p_.accel_psd);
  points_ = subsample(std::move(second.points_O), p_.max_leader_points);
  last_planes_.clear();
  last_measured_ns_ = second.t_ns;
  last_measured_p_ = second.p_O;
  diverging_since_.reset();
  clearSwitch();
  tentative_.reset();
  tentative_scan_.reset();
  scan_candidates_.clear();
  lost_p_.reset();
  ever_locked_ = true;
  ++stats_.locks;
}

void FusionTracker::trySelect(const DetectionFrame& frame) {
  auto h = hypothesisOf(frame, false);
  if (!h) return;
  if (tentative_ && h->t_ns > tentative_->t_ns) {
    if (nsToSeconds(h->t_ns - tentative_->t_ns) < p_.init_min_gap_s) return;  // too close for a velocity: keep it
    if (consistentPair(*tentative_, *h) && !twoPeople(*tentative_, tentative_scan_.get(), *h)) {
      const perception::LeaderHypothesis first = *tentative_;
      startTrack(first, std::move(*h));
      return;
    }
  }
  if (!tentative_ || h->t_ns >= tentative_->t_ns) {
    tentative_scan_.reset();
    for (const ScanEntry& e : scans_)
      if (e.t_ns == h->t_ns) {
        cloudOf(e);
        tentative_scan_ = e.cloud;
      }
    tentative_ = std::move(h);
  }
}

const Detection2D* FusionTracker::boxAround(const DetectionFrame& f, const Eigen::Vector3d& p_O, Pose3& X_OC) const {
  if (f.camera < 0 || static_cast<std::size_t>(f.camera) >= suite_.cameras.size()) return nullptr;
  const CameraInfo& cam = suite_.cameras[static_cast<std::size_t>(f.camera)];
  const auto X_OR = poses_.at(f.t_ns);
  X_OC = (X_OR ? X_OR->toPose3() : Pose3::identity()) * cam.X_RC;
  const Eigen::Vector3d q = X_OC.inverse() * p_O;
  if (!(q.z() > 0.1)) return nullptr;
  const CameraIntrinsics& k = cam.intrinsics;
  const double u = k.fx * q.x() / q.z() + k.cx, v = k.fy * q.y() / q.z() + k.cy;
  if (u < 0 || u > k.width - 1 || v < 0 || v > k.height - 1) return nullptr;
  const Detection2D* box = nullptr;
  double best_du = 0.0;
  for (const Detection2D& d : f.detections) {
    if (!perception::validBox(d) || d.score < p_.min_box_score) continue;
    if (u < d.u_min - p_.box_margin_px || u > d.u_max + p_.box_margin_px) continue;
    const double du = std::abs(u - 0.5 * (d.u_min + d.u_max));
    if (!box || du < best_du) {
      box = &d;
      best_du = du;
    }
  }
  return box;
}

FusionTracker::BearingEvidence FusionTracker::evidenceOf(TimeNs t_ns, double bearing_R,
                                                        const Eigen::Vector2d& track_O) const {
  BearingEvidence ev;
  if (suite_.cameras.empty()) {
    ev.near_other = true;  // nothing to check the bearing against
    return ev;
  }
  float z = 1.0f;
  if (!points_.empty()) {
    z = 0.0f;
    for (const Eigen::Vector3f& q : points_) z += q.z();
    z /= static_cast<float>(points_.size());
  }
  const Eigen::Vector3d track(track_O.x(), track_O.y(), z);
  const double gate = deg2rad(p_.gate_deg);
  for (const DetectionFrame& f : recent_boxes_) {
    if (std::abs(f.t_ns - t_ns) > kEvidenceSpanNs) continue;
    if (f.camera < 0 || static_cast<std::size_t>(f.camera) >= suite_.cameras.size()) continue;
    const CameraInfo& cam = suite_.cameras[static_cast<std::size_t>(f.camera)];
    Pose3 X_OC;
    const Detection2D* own = boxAround(f, track, X_OC);
    for (const Detection2D& d : f.detections) {
      if (!perception::validBox(d) || d.score < p_.min_box_score) continue;
      const double off = perception::angleToBox(perception::boxBearing(d, cam), bearing_R);
      if (&d == own) {
        ev.own_off_rad = std::min(ev.own_off_rad, off);
        continue;
      }
      ev.near_other |= off <= gate;
      ev.other_off_rad = std::min(ev.other_off_rad, off);
    }
  }
  return ev;
}

void FusionTracker::trySelectScan(const ScanEntry& entry) {
  std::vector<perception::LeaderHypothesis> people = scanHypotheses(entry, false);
  if (people.empty()) return;
  if (!scan_candidates_.empty()) {
    if (nsToSeconds(entry.t_ns - scan_candidates_.front().t_ns) < p_.init_min_gap_s) return;  // keep the earlier
    // The first person (nearest, or nearest in bearing) with a consistent earlier one, the closest of those.
    for (perception::LeaderHypothesis& h : people) {
      const perception::LeaderHypothesis* first = nullptr;
      for (const perception::LeaderHypothesis& a : scan_candidates_)
        if (consistentPair(a, h) && (!first || (a.p_O - h.p_O).norm() < (first->p_O - h.p_O).norm())) first = &a;
      if (first) {
        const perception::LeaderHypothesis a = *first;
        startTrack(a, std::move(h));
        return;
      }
    }
  }
  tentative_ = people.front();
  scan_candidates_ = std::move(people);
}

void FusionTracker::associate(const ScanEntry& entry) {
  const Eigen::Vector2d before = filter_.x().head<2>();
  filter_.predict(entry.t_ns, p_.accel_psd);
  const Eigen::Vector2d centre = filter_.x().head<2>();
  const Eigen::Vector3f shift((centre - before).x(), (centre - before).y(), 0.0f);
  Cloud predicted = points_;
  float mean_z = 0.0f;
  for (Eigen::Vector3f& q : predicted) {
    q += shift;
    mean_z += q.z();
  }
  if (!predicted.empty()) mean_z /= static_cast<float>(predicted.size());

  // The crop around the prediction, in O.
  const Eigen::Matrix3f R = entry.X_OL.R.cast<float>();
  const Eigen::Vector3f t = entry.X_OL.p.cast<float>();
  const Eigen::Vector2f c = centre.cast<float>();
  const float r2 = static_cast<float>(p_.crop_radius_m * p_.crop_radius_m);
  Cloud crop;
  for (const LidarPoint& pt : entry.scan->points) {
    if (!pt.valid || !std::isfinite(pt.x) || !std::isfinite(pt.y) || !std::isfinite(pt.z)) continue;
    const Eigen::Vector3f q = R * Eigen::Vector3f(pt.x, pt.y, pt.z) + t;
    if ((q.head<2>() - c).squaredNorm() <= r2) crop.push_back(q);
  }

  // Large planes: the previous scan's that still have support here, then RANSAC on the rest.
  std::vector<Eigen::Vector4f> planes;
  std::vector<int> rest;
  for (std::size_t i = 0; i < crop.size(); ++i) rest.push_back(static_cast<int>(i));
  const float thr = static_cast<float>(p_.planes.distance_threshold_m);
  for (const Eigen::Vector4f& pl : last_planes_) {
    std::vector<int> off;
    off.reserve(rest.size());
    for (int i : rest)
      if (std::abs(pl.head<3>().dot(crop[static_cast<std::size_t>(i)]) + pl[3]) > thr) off.push_back(i);
    if (rest.size() - off.size() >= static_cast<std::size_t>(p_.planes.min_inliers)) {
      planes.push_back(pl);
      rest.swap(off);
    }
  }
  if (static_cast<int>(planes.size()) < p_.planes.max_planes) {
    Cloud sub;
    sub.reserve(rest.size());
    for (int i : rest) sub.push_back(crop[static_cast<std::size_t>(i)]);
    perception::PlaneParams pp = p_.planes;
    pp.max_planes -= static_cast<int>(planes.size());
    const perception::PlaneRemoval removed = perception::removeLargePlanes(sub, pp);
    std::vector<int> kept;
    kept.reserve(removed.kept.size());
    for (int k : removed.kept) kept.push_back(rest[static_cast<std::size_t>(k)]);
    rest.swap(kept);
    planes.insert(planes.end(), removed.planes.begin(), removed.planes.end());
  }
  last_planes_ = planes;
  Cloud candidates;
  candidates.reserve(rest.size());
  for (int i : rest) candidates.push_back(crop[static_cast<std::size_t>(i)]);

  // The image box bound: a person box containing the prediction's projection, in a camera close in time.
  std::vector<char> allowed;
  if (p_.box_bound) {
    for (const DetectionFrame& f : recent_boxes_) {
      if (std::abs(nsToSeconds(f.t_ns - entry.t_ns)) > p_.max_box_scan_dt_s) continue;
      Pose3 X_OC;
      const Detection2D* box = boxAround(f, Eigen::Vector3d(centre.x(), centre.y(), mean_z), X_OC);
      if (!box) continue;
      const CameraInfo& cam = suite_.cameras[static_cast<std::size_t>(f.camera)];
      allowed.assign(candidates.size(), 0);
      for (int i : perception::frustumIndices(candidates, X_OC, cam.intrinsics, *box, p_.box_margin_px, 1e9))
        allowed[static_cast<std::size_t>(i)] = 1;
      break;
    }
  }

  // Nearest neighbours of the predicted points, then the trim.
  std::vector<int> matched;
  if (!candidates.empty() && !predicted.empty()) {
    const perception::KdTree tree(candidates);
    const double radius = std::min(p_.max_association_radius_m,
                                   p_.association_radius_m + p_.coast_radius_growth_mps *
                                                                 std::max(0.0, nsToSeconds(entry.t_ns - last_measured_ns_) - 0.15));
    std::vector<char> taken(candidates.size(), 0);
    std::vector<int> found;
    const std::size_t n = predicted.size(), m = std::min(n, static_cast<std::size_t>(p_.max_query_points));
    for (std::size_t k = 0; k < m; ++k) {
      const Eigen::Vector3f& q = predicted[k * n / m];
      found.clear();
      tree.radiusNeighbours(q, radius, p_.max_neighbours, found);
      for (int i : found) {
        const auto s = static_cast<std::size_t>(i);
        if (taken[s] || (!allowed.empty() && !allowed[s])) continue;
        taken[s] = 1;
        matched.push_back(i);
      }
    }
  }
  std::vector<std::pair<float, int>> by_distance;
  by_distance.reserve(matched.size());
  for (int i : matched) by_distance.emplace_back((candidates[static_cast<std::size_t>(i)].head<2>() - c).squaredNorm(), i);
  std::sort(by_distance.begin(), by_distance.end());
  const auto keep = static_cast<std::size_t>(std::ceil((1.0 - p_.trim_fraction) * static_cast<double>(by_distance.size())));
  std::vector<int> kept;
  kept.reserve(keep);
  for (std::size_t k = 0; k < keep && k < by_distance.size(); ++k) kept.push_back(by_distance[k].second);

  if (kept.size() >= static_cast<std::size_t>(p_.min_points)) {
    const Eigen::Vector2d z = perception::bodyCentre(candidates, kept, entry.X_OL.p, p_.surface_to_centre_m);
    if (filter_.nis(z, p_.measurement_std_m) <= p_.nis_gate) {
      filter_.update(z, p_.measurement_std_m);
      Cloud next;
      next.reserve(kept.size());
      std::sort(kept.begin(), kept.end());
      for (int i : kept) next.push_back(candidates[static_cast<std::size_t>(i)]);
      points_ = subsample(std::move(next), p_.max_leader_points);
      last_measured_ns_ = entry.t_ns;
      last_measured_p_ = filter_.x().head<2>();
      ++stats_.measurements;
      return;
    }
  }
  points_ = std::move(predicted);  // occluded or an outlier: prediction only
  ++stats_.coasted;
}

void FusionTracker::clearSwitch() {
  switch_since_.reset();
  switch_due_ = false;
  switch_hyps_.clear();
}

bool FusionTracker::lineOfSightBlocked(TimeNs t_ns, const Eigen::Vector2d& track_O) const {
  const ScanEntry* scan = nullptr;
  for (const ScanEntry& e : scans_)
    if (!scan || std::abs(e.t_ns - t_ns) < std::abs(scan->t_ns - t_ns)) scan = &e;
  if (!scan) return false;
  const auto X_OR = poses_.at(t_ns);
  const Eigen::Vector2d array_O = (X_OR ? *X_OR : Pose2{}) * Eigen::Vector2d(suite_.aoa.X_RA.p.head<2>());
  const Eigen::Vector2d d = track_O - array_O;
  const double range = d.norm();
  if (!(range > p_.blocked_gap_m)) return false;
  const Eigen::Vector2d u = d / range;
  const double nearer_than = range - p_.blocked_gap_m, ground = p_.selection.ground_band_m;
  int blocking = 0;
  for (const Eigen::Vector3f& q : cloudOf(*scan)) {
    if (!(q.z() > ground && q.z() <= p_.blocked_max_height_m)) continue;
    const Eigen::Vector2d w = q.head<2>().cast<double>() - array_O;
    const double along = w.dot(u);
    if (!(along > 0.0 && along < nearer_than)) continue;
    if (std::abs(u.x() * w.y() - u.y() * w.x()) <= p_.blocked_half_width_m && ++blocking >= p_.blocked_min_points)
      return true;
  }
  return false;
}

void FusionTracker::trySwitchFrame(const DetectionFrame& frame) {
  if (!switch_since_ || !filter_.initialised()) return;
  if (frame.camera < 0 || static_cast<std::size_t>(frame.camera) >= suite_.cameras.size()) return;
  const std::vector<GateBearing>& bearings = bearingsAt(frame.t_ns);
  if (bearings.empty()) return;
  const double bearing = bearings.front().bearing_R_rad;
  const CameraInfo& cam = suite_.cameras[static_cast<std::size_t>(frame.camera)];
  Eigen::Vector4d x;
  Eigen::Matrix4d P;
  filter_.predicted(frame.t_ns, p_.accel_psd, x, P);
  float z = 1.0f;
  if (!points_.empty()) {
    z = 0.0f;
    for (const Eigen::Vector3f& q : points_) z += q.z();
    z /= static_cast<float>(points_.size());
  }
  Pose3 X_OC;
  const Detection2D* own = boxAround(frame, Eigen::Vector3d(x.x(), x.y(), z), X_OC);
  const double own_off =
      own ? perception::angleToBox(perception::boxBearing(*own, cam), bearing) : std::numeric_limits<double>::infinity();
  // The other person's box the bearing points at (nearer than the track's), nearest centre first.
  const Detection2D* target = nullptr;
  double best = 0.0;
  for (const Detection2D& d : frame.detections) {
    if (&d == own || !perception::validBox(d) || d.score < p_.min_box_score) continue;
    const perception::BoxBearing b = perception::boxBearing(d, cam);
    const double off = perception::angleToBox(b, bearing);
    if (off > deg2rad(p_.switch_margin_deg) || !(off < own_off)) continue;
    const double centre = std::abs(angleDiff(bearing, b.centre_rad));
    if (!target || centre < best) {
      target = &d;
      best = centre;
    }
  }
  if (!target) return;
  const ScanEntry* scan = scanNear(frame.t_ns);
  if (!scan) return;
  auto h = perception::hypothesisFromBox(cloudOf(*scan), scan->t_ns, scan->X_OL.p, X_OC, cam.intrinsics, *target,
                                         p_.selection);
  if (!h) return;
  ++stats_.hypotheses;
  filter_.predicted(h->t_ns, p_.accel_psd, x, P);
  if ((h->p_O - x.head<2>()).norm() <= p_.init_position_tol_m) return;  // the track's own body (the occluder's mass)
  if (!switch_hyps_.empty() && h->t_ns <= switch_hyps_.back().h.t_ns) return;
  switch_hyps_.push_back({std::move(*h), scan->cloud});
  const TimeNs newest = switch_hyps_.back().h.t_ns;
  switch_hyps_.erase(std::remove_if(switch_hyps_.begin(), switch_hyps_.end(),
                                    [&](const SwitchHypothesis& s) { return nsToSeconds(newest - s.h.t_ns) > p_.init_max_gap_s; }),
                     switch_hyps_.end());
}

bool FusionTracker::trySwitch() {
  if (!switch_due_ || switch_hyps_.size() < 2) return false;
  const SwitchHypothesis second = switch_hyps_.back();
  for (std::size_t i = switch_hyps_.size() - 1; i-- > 0;) {
    const SwitchHypothesis& first = switch_hyps_[i];
    if (!consistentPair(first.h, second.h) || twoPeople(first.h, first.scan.get(), second.h)) continue;
    const perception::LeaderHypothesis a = first.h;
    startTrack(a, second.h);
    ++stats_.switches;
    return true;
  }
  return false;
}

void FusionTracker::giveUp(TimeNs t_ns, bool divergence) {
  lost_p_ = last_measured_p_;
  lost_since_ns_ = t_ns;
  filter_.reset();
  points_.clear();
  tentative_.reset();
  tentative_scan_.reset();
  scan_candidates_.clear();
  diverging_since_.reset();
  clearSwitch();
  last_planes_.clear();
  ++stats_.restarts;
  if (divergence) ++stats_.divergence_restarts;
}

void FusionTracker::monitor(TimeNs t_ns, const std::vector<GateBearing>& bearings_R) {
  if (!filter_.initialised() || !p_.aoa_monitor || !p_.aoa_after_first_lock) return;
  Eigen::Vector4d x;
  Eigen::Matrix4d P;
  filter_.predicted(t_ns, p_.accel_psd, x, P);
  const auto X_OR = poses_.at(t_ns);
  const Eigen::Vector2d p_R = (X_OR ? X_OR->inverse() : Pose2{}) * Eigen::Vector2d(x.head<2>());
  const Eigen::Vector2d d = p_R - suite_.aoa.X_RA.p.head<2>();
  if (d.norm() < 1e-3) return;
  const double track = std::atan2(d.y(), d.x());
  // Per candidate: within divergence_deg of the track and, with divergence_nearest_box, not nearer to
  // another person's box than to the track's. The first candidate agreeing resets the count; only a
  // later one agreeing holds it (or resets it, later_agreement_resets); none agreeing counts, but does
  // not start the count (divergence_needs_person) unless a candidate lies near another person's box.
  bool first_agrees = false, later_agrees = false, near_other = false, first_at_other = false, first_beside = false,
       first_own_box = false;
  for (std::size_t k = 0; k < bearings_R.size(); ++k) {
    const BearingEvidence ev = evidenceOf(t_ns, bearings_R[k].bearing_R_rad, x.head<2>());
    const bool own_known = std::isfinite(ev.own_off_rad);
    const bool nearer_other = own_known ? ev.other_off_rad < ev.own_off_rad : ev.other_off_rad <= 0.0;
    if (k == 0) {
      first_at_other = ev.other_off_rad <= deg2rad(p_.switch_margin_deg) && (!own_known || ev.other_off_rad < ev.own_off_rad);
      first_beside = ev.other_off_rad > 0.0;
      first_own_box = own_known;
    }
    const bool agrees = std::abs(angleDiff(bearings_R[k].bearing_R_rad, track)) <= deg2rad(p_.divergence_deg) &&
                        !(p_.divergence_nearest_box && nearer_other);
    if (agrees && k == 0) first_agrees = true;
    if (agrees && k > 0) later_agrees = true;
    near_other = near_other || ev.near_other;
  }
  if (first_agrees || (later_agrees && use_.later_agreement_resets)) {
    if (!first_agrees) ++stats_.later_candidate_agreements;
    diverging_since_.reset();
    clearSwitch();
    return;
  }
  if (later_agrees) {
    // Only a later candidate agrees: the disagreement time holds (this interval does not count).
    ++stats_.later_candidate_agreements;
    last_monitored_ns_ = t_ns;
    clearSwitch();
    return;
  }
  // Every bearing disagrees: the switch's run of first bearings at another person goes on or ends; a
  // bearing only beside that person's box (within the margin, not inside) ends it too when a person blocks
  // the track's line of sight (a box around the track and LiDAR points in front of it): the bearing is then
  // the multipath's, not the beacon's beside a body.
  if (p_.switch_time_s > 0.0 && first_at_other && first_beside && first_own_box && p_.switch_clear_path &&
      lineOfSightBlocked(t_ns, x.head<2>())) {
    ++stats_.blocked_switch_cycles;
    first_at_other = false;
  }
  if (p_.switch_time_s > 0.0 && first_at_other) {
    if (!switch_since_) switch_since_ = t_ns;
    switch_due_ = nsToSeconds(t_ns - *switch_since_) >= p_.switch_time_s;
  } else {
    clearSwitch();
  }
  // While the track coasts (its latest scan gave no measurement) the bearing is no evidence against it:
  // the disagreement time holds.
  if (!p_.monitor_while_coasting && last_measured_ns_ < filter_.time()) {
    ++stats_.coasting_disagreements;
    last_monitored_ns_ = t_ns;
    return;
  }
  // A disagreeing bearing that points at nobody (a blocked direct path, multipath) does not start the
  // count; once started, the count runs until an agreeing bearing.
  if (!diverging_since_ && p_.divergence_needs_person && !near_other) return;
  if (!diverging_since_) {
    diverging_since_ = t_ns;
    diverged_ns_ = 0;
  } else {
    diverged_ns_ += t_ns - last_monitored_ns_;
  }
  last_monitored_ns_ = t_ns;
  if (nsToSeconds(diverged_ns_) > p_.divergence_time_s) giveUp(t_ns, true);
}

LeaderEstimate FusionTracker::update(const SensorFrame& m) {
  bearings_.clear();
  for (const Odometry& o : m.odometry) poses_.add(o);
  recent_boxes_.erase(std::remove_if(recent_boxes_.begin(), recent_boxes_.end(),
                                     [&](const DetectionFrame& f) { return m.t_ns - f.t_ns > kBoxSpanNs; }),
                      recent_boxes_.end());
  recent_boxes_.insert(recent_boxes_.end(), m.detections.begin(), m.detections.end());
  if (suite_.has_aoa && estimator_) {
    if (use_.lidar_walls && suite_.has_lidar && !m.lidar.empty() && !m.aoa.empty() && estimator_->usesKnownWalls()) {
      estimator_->setKnownWalls(wallsFromScan(m.lidar.back(), suite_.lidar.X_RL, suite_.aoa.X_RA, use_.walls, wall_rng_));
      // A leader standing in front of a wall is not behind it: with a track, the wall test looks near its range.
      double lo = 0.0, hi = 0.0;  // lo >= hi: the estimator's own window
      if (filter_.initialised()) {
        const auto X_OR = poses_.at(m.t_ns);
        const Eigen::Vector2d p_R = (X_OR ? X_OR->inverse() : Pose2{}) * Eigen::Vector2d(filter_.x().head<2>());
        const double r = (p_R - suite_.aoa.X_RA.p.head<2>()).norm();
        lo = std::max(0.0, r - use_.wall_range_margin_m);
        hi = r + use_.wall_range_margin_m;
      }
      estimator_->setRangeHint(lo, hi);
    }
    const double yaw_RA = yawOf(suite_.aoa.X_RA.R);
    for (const AoaCycle& cycle : m.aoa) {
      const aoa::Estimate e = estimator_->estimate(cycle);
      AoaBearing b;
      b.t_ns = cycle.t_ns;
      b.valid = e.valid && std::isfinite(e.bearing_rad);
      if (b.valid) {
        b.raw_A_rad = e.bearing_rad;
        b.used_A_rad = median_.push(e.bearing_rad);
        const auto X_OR = poses_.at(cycle.t_ns);
        const double yaw_OA = yaw_RA + (X_OR ? X_OR->yaw : 0.0);
        bearings_O_.clear();
        bearings_O_.push_back({wrapToPi(b.used_A_rad + yaw_OA), 1.0});
        const int n = std::min({e.num_candidates, use_.max_candidates, aoa::kMaxBearingCandidates});
        for (int k = 1; k < n; ++k) {
          const aoa::BearingCandidate& c = e.candidates[static_cast<std::size_t>(k)];
          if (!std::isfinite(c.bearing_rad) || !(c.relative_power >= use_.min_relative_power)) continue;
          bearings_O_.push_back({wrapToPi(c.bearing_rad + yaw_OA), std::clamp(c.relative_power, 0.0, 1.0)});
          b.more_A_rad.push_back(c.bearing_rad);
        }
        bearing_t_ns_ = cycle.t_ns;
        if (useAoa()) monitor(cycle.t_ns, bearingsAt(cycle.t_ns));
      }
      bearings_.push_back(b);
    }
  }
  if (suite_.has_lidar) {
    for (const LidarScan& s : m.lidar) {
      if (!scans_.empty() && s.t_ns <= scans_.back().t_ns) continue;
      const auto X_OR = poses_.at(s.t_ns);
      ScanEntry e{s.t_ns, (X_OR ? X_OR->toPose3() : Pose3::identity()) * suite_.lidar.X_RL,
                  std::make_shared<const LidarScan>(s), nullptr};
      scans_.push_back(std::move(e));
    }
    while (scans_.size() > kMaxScans || (!scans_.empty() && scans_.back().t_ns - scans_.front().t_ns > kScanSpanNs))
      scans_.pop_front();
  }

  if (!filter_.initialised()) {
    if (p_.select_from_scan) {
      for (const ScanEntry& e : scans_)
        if (e.t_ns > selected_scan_ns_ && !filter_.initialised()) {
          selected_scan_ns_ = e.t_ns;
          trySelectScan(e);
        }
    } else {
      for (const DetectionFrame& f : m.detections) {
        trySelect(f);
        if (filter_.initialised()) break;
      }
    }
  }
  if (filter_.initialised()) {
    if (switch_since_ && !p_.select_from_scan) {
      for (const DetectionFrame& f : m.detections) trySwitchFrame(f);
      trySwitch();
    }
    for (const ScanEntry& e : scans_) {
      if (e.t_ns <= filter_.time()) continue;
      associate(e);
      if (p_.select_from_scan && nsToSeconds(e.t_ns - last_measured_ns_) >= p_.reacquire_after_s) {
        // The scan's people nearest to the prediction first; the first that passes the gates re-seeds.
        std::vector<perception::LeaderHypothesis> people = scanHypotheses(e, true);
        const Eigen::Vector2d at = filter_.x().head<2>();
        std::stable_sort(people.begin(), people.end(), [&](const auto& a, const auto& b) {
          return (a.p_O - at).squaredNorm() < (b.p_O - at).squaredNorm();
        });
        for (perception::LeaderHypothesis& h : people) {
          reacquireWith(std::move(h));
          if (last_measured_ns_ == e.t_ns) break;
        }
      }
    }
    selected_scan_ns_ = scans_.empty() ? selected_scan_ns_ : scans_.back().t_ns;
    if (!p_.select_from_scan && nsToSeconds(m.t_ns - last_measured_ns_) >= p_.reacquire_after_s)
      for (const DetectionFrame& f : m.detections) tryReacquire(f);
    if (nsToSeconds(m.t_ns - last_measured_ns_) > p_.max_coast_s) {
      giveUp(m.t_ns, false);
    }
  }
  if (tentative_ && nsToSeconds(m.t_ns - tentative_->t_ns) > p_.init_max_gap_s) {
    tentative_.reset();
    tentative_scan_.reset();
    scan_candidates_.clear();
  }

  LeaderEstimate& e = estimate_;
  e = LeaderEstimate{};
  e.t_ns = m.t_ns;
  if (filter_.initialised()) {
    Eigen::Vector4d x;
    filter_.predicted(m.t_ns, p_.accel_psd, x, e.P);
    e.state = TrackState::kLocked;
    e.has_position = true;
    e.p_OL = x.head<2>();
    e.v_OL = x.tail<2>();
  } else if (lost_p_ && nsToSeconds(m.t_ns - lost_since_ns_) <= p_.lost_hold_s) {
    e.state = TrackState::kLost;  // until a new lock, even with a tentative hypothesis
    e.has_position = true;
    e.p_OL = *lost_p_;
  } else if (tentative_) {
    lost_p_.reset();
    e.state = TrackState::kTentative;
    e.has_position = true;
    e.p_OL = tentative_->p_O;
  } else {
    lost_p_.reset();
    e.state = TrackState::kSearching;
  }
  return e;
}

}  // namespace leash::tracking

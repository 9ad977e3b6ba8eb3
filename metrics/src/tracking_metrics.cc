#include "leash/metrics/tracking_metrics.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <Eigen/Cholesky>

#include "leash/core/time.h"

namespace leash::metrics {

std::optional<int> personOn(const Eigen::Vector2d& p_W, const GroundTruth& truth, double radius_m) {
  const PersonTruth* best = nullptr;
  double best_m = std::numeric_limits<double>::infinity();
  for (const PersonTruth& person : truth.people) {
    const double d = (person.p_W - p_W).norm();
    const bool better = d < best_m || (d == best_m && best &&
                                       ((person.is_leader && !best->is_leader) ||
                                        (person.is_leader == best->is_leader && person.id < best->id)));
    if (better) {
      best = &person;
      best_m = d;
    }
  }
  if (!best || !(best_m <= radius_m)) return std::nullopt;
  return best->id;
}

TrackingStatistics::TrackingStatistics(const TrackingScoring& scoring) : s_(scoring) {
  if (!(s_.update_period_s > 0)) throw std::invalid_argument("TrackingStatistics: update_period_s must be > 0");
  if (!(s_.identity_radius_m > 0)) throw std::invalid_argument("TrackingStatistics: identity_radius_m must be > 0");
  if (!(s_.wrong_lock_min_s > 0)) throw std::invalid_argument("TrackingStatistics: wrong_lock_min_s must be > 0");
}

void TrackingStatistics::addUpdate(const TrackerUpdate& u, const GroundTruth& truth) {
  const PersonTruth* leader = nullptr;
  for (const PersonTruth& p : truth.people)
    if (p.is_leader) leader = &p;
  if (!leader) return;
  Record r{u.t_ns, u.locked, u.has_position, On::kNobody, 0.0, std::nullopt};
  if (u.has_position) {
    r.error_m = (u.p_W - leader->p_W).norm();
    if (const auto id = personOn(u.p_W, truth, s_.identity_radius_m))
      r.on = *id == leader->id ? On::kLeader : On::kOther;
    const Eigen::LLT<Eigen::Matrix4d> llt(u.P_W);
    if (u.P_W.allFinite() && llt.info() == Eigen::Success) {
      Eigen::Vector4d e;
      e << u.p_W - leader->p_W, u.v_W - leader->v_W;
      const double nees = e.dot(llt.solve(e));
      if (std::isfinite(nees)) r.nees = nees;
    }
  }
  records_.push_back(r);
}

std::vector<std::pair<std::string, double>> TrackingStatistics::toNamedValues() const {
  std::vector<std::pair<std::string, double>> m;
  if (records_.empty()) return m;
  const double T = s_.update_period_s;
  const TimeNs t0 = records_.front().t_ns;
  const double end_s = nsToSeconds(records_.back().t_ns - t0) + T;
  std::size_t first = 0;
  while (first < records_.size() && !(records_[first].locked && records_[first].has_position)) ++first;
  if (first == records_.size()) {
    m.emplace_back("leader_id_accuracy", 0.0);
    m.emplace_back("wrong_lock_events", 0.0);
    m.emplace_back("wrong_lock_time_s", 0.0);
    m.emplace_back("track_loss_rate", 1.0);
    m.emplace_back("time_to_lock_s", end_s);
    return m;
  }
  std::size_t counted = 0, on_leader = 0, on_other = 0, lost = 0, positions = 0, nees_n = 0;
  double squared_m2 = 0.0, nees_sum = 0.0;
  for (std::size_t i = first; i < records_.size(); ++i) {
    const Record& r = records_[i];
    ++counted;
    if (r.on == On::kLeader) ++on_leader;
    if (r.on == On::kOther) ++on_other;
    if (!r.locked || !r.has_position) ++lost;
    if (r.has_position) {
      squared_m2 += r.error_m * r.error_m;
      ++positions;
    }
    if (r.nees) {
      nees_sum += *r.nees;
      ++nees_n;
    }
  }
  // Wrong locks: stretches between updates on the leader.
  int events = 0;
  double recovery_sum_s = 0.0;
  for (std::size_t i = first; i < records_.size();) {
    if (records_[i].on == On::kLeader) {
      ++i;
      continue;
    }
    std::size_t j = i, others = 0, first_other = records_.size();
    for (; j < records_.size() && records_[j].on != On::kLeader; ++j) {
      if (records_[j].on != On::kOther) continue;
      if (others++ == 0) first_other = j;
    }
    if (others > 0 && static_cast<double>(others) * T >= s_.wrong_lock_min_s - 1e-9) {
      ++events;
      const double end = j < records_.size() ? nsToSeconds(records_[j].t_ns - t0) : end_s;
      recovery_sum_s += end - nsToSeconds(records_[first_other].t_ns - t0);
    }
    i = j;
  }
  const auto share = [counted](std::size_t n) { return static_cast<double>(n) / static_cast<double>(counted); };
  m.emplace_back("leader_id_accuracy", share(on_leader));
  m.emplace_back("wrong_lock_events", events);
  m.emplace_back("wrong_lock_time_s", static_cast<double>(on_other) * T);
  if (events > 0) m.emplace_back("recovery_time_s", recovery_sum_s / events);
  if (positions > 0) m.emplace_back("leader_pos_rmse_m", std::sqrt(squared_m2 / static_cast<double>(positions)));
  m.emplace_back("track_loss_rate", share(lost));
  m.emplace_back("time_to_lock_s", nsToSeconds(records_[first].t_ns - t0));
  if (nees_n > 0) m.emplace_back("nees_mean", nees_sum / static_cast<double>(nees_n));
  return m;
}

std::vector<std::string> TrackingStatistics::names() {
  return {"leader_id_accuracy", "wrong_lock_events", "wrong_lock_time_s", "recovery_time_s", "leader_pos_rmse_m",
          "track_loss_rate",    "time_to_lock_s",    "nees_mean"};
}

TrackSegments::TrackSegments(double update_period_s) : T_(update_period_s) {
  if (!(update_period_s > 0)) throw std::invalid_argument("TrackSegments: update_period_s must be > 0");
}

int TrackSegments::addUpdate(bool locked, bool has_position, const Eigen::Vector2d& p_O) {
  ++updates_;
  if (!locked || !has_position || !p_O.allFinite()) {
    in_track_ = false;
    return -1;
  }
  ++locked_;
  if (!in_track_) {
    tracks_.push_back(Track{0, 0.0, p_O});
    in_track_ = true;
  }
  Track& t = tracks_.back();
  t.path_m += (p_O - t.last).norm();
  t.last = p_O;
  ++t.updates;
  return static_cast<int>(tracks_.size()) - 1;
}

std::vector<std::pair<std::string, double>> TrackSegments::toNamedValues() const {
  std::vector<std::pair<std::string, double>> m;
  if (updates_ == 0) return m;
  m.emplace_back("track_count", static_cast<double>(tracks_.size()));
  if (!tracks_.empty()) {
    double sum = 0.0, longest = 0.0, path = 0.0;
    for (const Track& t : tracks_) {
      sum += static_cast<double>(t.updates) * T_;
      longest = std::max(longest, static_cast<double>(t.updates) * T_);
      path = std::max(path, t.path_m);
    }
    m.emplace_back("track_length_mean_s", sum / static_cast<double>(tracks_.size()));
    m.emplace_back("track_length_max_s", longest);
    m.emplace_back("track_path_max_m", path);
  }
  m.emplace_back("locked_time_rate", static_cast<double>(locked_) / static_cast<double>(updates_));
  return m;
}

std::vector<std::string> TrackSegments::names() {
  return {"track_count", "track_length_mean_s", "track_length_max_s", "track_path_max_m", "locked_time_rate"};
}

}  // namespace leash::metrics

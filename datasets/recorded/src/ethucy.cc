// ETH/UCY trajectory reader and interpolating replay (see ethucy.h).
#include "leash/recorded/ethucy.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include "leash/core/angles.h"
#include "leash/core/error.h"
#include "quote.h"

namespace leash::recorded {

void EthUcyParams::validate() const {
  params::checkFields(*this);
  if (time_window_end_s >= 0.0 && time_window_end_s < time_window_start_s)
    throw ParamError("time_window_end_s",
                     "expected a negative value (no end) or a time >= time_window_start_s (" +
                         params::formatNumber(time_window_start_s) + "), got " +
                         params::formatNumber(time_window_end_s));
}

namespace {

/// Parses one number token entirely; false if it is not a number.
bool parseNumber(const std::string& token, double& out) {
  const char* begin = token.c_str();
  char* end = nullptr;
  out = std::strtod(begin, &end);
  return end != begin && *end == '\0';
}

std::string trimmed(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

struct LastRow {
  std::int64_t frame;
  std::size_t line;
  TimeNs t_ns;  // simulated time if the row was kept, else 0 (only compared between kept rows)
  bool kept;
};

/// Tolerance of the end-of-file check [s]: file times are products like 3 * 0.4 = 1.2000000000000002,
/// and a window ending at the printed 1.2 must not count as running past them.
constexpr double kEndToleranceS = 1e-6;

/// A time in messages with 15 significant digits (1.2000000000000002 reads 1.2; below 1e9 s the
/// rounding is under kEndToleranceS, so a printed end time passes the end-of-file check).
std::string seconds(double t_s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.15g", t_s);
  return buf;
}

std::string windowText(const EthUcyParams& p) {
  return "[" + seconds(p.time_window_start_s) +
         (p.time_window_end_s < 0.0 ? " s, end of file]" : ", " + seconds(p.time_window_end_s) + "] s");
}

}  // namespace

std::vector<PersonTrack> readEthUcy(const std::string& path, const EthUcyParams& params) {
  params.validate();
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open ETH/UCY trajectory file");

  const double c = std::cos(deg2rad(params.rotation_deg));
  const double s = std::sin(deg2rad(params.rotation_deg));
  std::map<int, PersonTrack> tracks;
  std::map<int, LastRow> last;  // over all rows, inside the window or not
  std::string line;
  std::size_t line_no = 0;
  std::size_t rows = 0;
  double first_time_s = 0.0, last_time_s = 0.0;  // file-time range over all rows
  while (std::getline(in, line)) {
    ++line_no;
    const std::string text = trimmed(line);
    if (text.empty()) continue;
    const std::string where = path + ":" + std::to_string(line_no) + ": ";
    std::istringstream fields(text);
    std::string token;
    double v[4];
    int n = 0;
    bool ok = true;
    while (fields >> token) {
      if (n == 4 || !parseNumber(token, v[n])) {
        ok = false;
        break;
      }
      ++n;
    }
    if (!ok || n != 4)
      throw InputError(where + "expected 4 numbers 'frame ped_id x y', got '" + internal::quoteForMessage(text) + "'");
    for (double x : v)
      if (!std::isfinite(x)) throw InputError(where + "non-finite number in '" + internal::quoteForMessage(text) + "'");
    if (v[0] != std::floor(v[0]) || v[1] != std::floor(v[1]) || std::fabs(v[0]) > 9e15 ||
        std::fabs(v[1]) > 2e9)
      throw InputError(where + "expected an integer frame and ped_id, got '" + internal::quoteForMessage(text) + "'");
    if (std::fabs(v[2]) > kEthUcyMaxPositionM || std::fabs(v[3]) > kEthUcyMaxPositionM)
      throw InputError(where + "position (" + params::formatNumber(v[2]) + ", " + params::formatNumber(v[3]) +
                       ") is beyond 1e6 m of the file origin");
    const auto frame = static_cast<std::int64_t>(v[0]);
    const int id = static_cast<int>(v[1]);
    const auto prev = last.find(id);
    if (prev != last.end() && frame <= prev->second.frame)
      throw InputError(where + "person " + std::to_string(id) + " frame " + std::to_string(frame) +
                       " is not after its previous frame " + std::to_string(prev->second.frame) +
                       " (line " + std::to_string(prev->second.line) + ")");

    const double file_time_s =
        static_cast<double>(frame) / params.frame_step * params.frame_period_s;
    if (!(std::fabs(file_time_s) <= kEthUcyMaxTimeS))
      throw InputError(where + "frame " + std::to_string(frame) + " is at file time " +
                       seconds(file_time_s) +
                       " s (frame / frame_step * frame_period_s), beyond the 1e9 s (about 31 years) a replay can "
                       "place on the simulated clock");
    first_time_s = rows == 0 ? file_time_s : std::min(first_time_s, file_time_s);
    last_time_s = rows == 0 ? file_time_s : std::max(last_time_s, file_time_s);
    ++rows;
    LastRow row{frame, line_no, 0, false};
    const bool inside = file_time_s >= params.time_window_start_s &&
                        (params.time_window_end_s < 0.0 || file_time_s <= params.time_window_end_s);
    if (inside) {
      TrackPoint p;
      p.frame = frame;
      // |each term| <= 1e9 s, so the sum is exact to well below a nanosecond step and fits the clock.
      p.t_ns = secondsToNs(file_time_s - params.time_window_start_s + params.time_offset_s);
      if (prev != last.end() && prev->second.kept && p.t_ns <= prev->second.t_ns)
        throw InputError(where + "person " + std::to_string(id) + " frame " + std::to_string(frame) +
                         " lands on the same simulated nanosecond as its previous frame " +
                         std::to_string(prev->second.frame) + " (line " + std::to_string(prev->second.line) +
                         "): frame_period_s " + params::formatNumber(params.frame_period_s) + " is too small");
      p.x_m = c * v[2] - s * v[3] + params.translation_x_m;
      p.y_m = s * v[2] + c * v[3] + params.translation_y_m;
      PersonTrack& track = tracks[id];
      track.id = id;
      track.points.push_back(p);
      row.t_ns = p.t_ns;
      row.kept = true;
    }
    last[id] = row;
  }
  if (in.bad()) throw InputError(path + ": cannot open ETH/UCY trajectory file");
  if (rows == 0) throw InputError(path + ": no trajectory rows");
  const std::string span = "[" + seconds(first_time_s) + ", " + seconds(last_time_s) + "] s";
  if (tracks.empty())
    throw InputError(path + ": no row in the time window " + windowText(params) +
                     " (file time = frame / frame_step * frame_period_s); the file's rows span file times " + span);
  if (params.time_window_end_s > last_time_s + kEndToleranceS)
    throw InputError(path + ": the time window " + windowText(params) +
                     " runs past the end of the file, whose rows span file times " + span +
                     "; set time_window_end_s to at most " + seconds(last_time_s) +
                     ", or to -1 to replay to the end");

  std::vector<PersonTrack> out;
  out.reserve(tracks.size());
  for (auto& [id, track] : tracks) out.push_back(std::move(track));
  return out;
}

EthUcyReplay::EthUcyReplay(std::vector<PersonTrack> tracks, double max_gap_s)
    : tracks_(std::move(tracks)) {
  if (!(max_gap_s <= kEthUcyMaxTimeS))
    throw std::invalid_argument("EthUcyReplay: max_gap_s " + params::formatNumber(max_gap_s) + " is not <= 1e9 s");
  max_gap_ns_ = max_gap_s < 0.0 ? -1 : secondsToNs(max_gap_s);
  std::sort(tracks_.begin(), tracks_.end(),
            [](const PersonTrack& a, const PersonTrack& b) { return a.id < b.id; });
  bool first = true;
  for (const PersonTrack& track : tracks_) {
    if (track.points.empty())
      throw std::invalid_argument("EthUcyReplay: person " + std::to_string(track.id) + " has no rows");
    for (std::size_t i = 1; i < track.points.size(); ++i)
      if (track.points[i].t_ns <= track.points[i - 1].t_ns)
        throw std::invalid_argument("EthUcyReplay: person " + std::to_string(track.id) +
                                    " has times that do not strictly increase");
    const TimeNs t0 = track.points.front().t_ns;
    const TimeNs t1 = track.points.back().t_ns;
    start_ns_ = first ? t0 : std::min(start_ns_, t0);
    end_ns_ = first ? t1 : std::max(end_ns_, t1);
    first = false;
  }
}

std::optional<PersonState> EthUcyReplay::stateOf(const PersonTrack& track, TimeNs t_ns) const {
  const auto& pts = track.points;
  if (t_ns < pts.front().t_ns || t_ns > pts.back().t_ns) return std::nullopt;
  const auto bridged = [&](std::size_t i) {  // is segment i -> i+1 interpolated?
    return max_gap_ns_ < 0 || pts[i + 1].t_ns - pts[i].t_ns <= max_gap_ns_;
  };
  const auto velocity = [&](std::size_t i, PersonState& st) {  // segment i -> i+1
    const double dt = nsToSeconds(pts[i + 1].t_ns - pts[i].t_ns);
    st.vx_mps = (pts[i + 1].x_m - pts[i].x_m) / dt;
    st.vy_mps = (pts[i + 1].y_m - pts[i].y_m) / dt;
  };
  PersonState st;
  st.id = track.id;
  // First row with time > t_ns; i is the row at or before t_ns.
  const auto it = std::upper_bound(pts.begin(), pts.end(), t_ns,
                                   [](TimeNs t, const TrackPoint& p) { return t < p.t_ns; });
  const auto i = static_cast<std::size_t>(it - pts.begin()) - 1;
  if (pts[i].t_ns == t_ns) {  // exactly on a row
    st.x_m = pts[i].x_m;
    st.y_m = pts[i].y_m;
    if (i + 1 < pts.size() && bridged(i))
      velocity(i, st);
    else if (i > 0 && bridged(i - 1))
      velocity(i - 1, st);
    return st;
  }
  if (!bridged(i)) return std::nullopt;  // inside a gap
  const double a = static_cast<double>(t_ns - pts[i].t_ns) /
                   static_cast<double>(pts[i + 1].t_ns - pts[i].t_ns);
  st.x_m = pts[i].x_m + a * (pts[i + 1].x_m - pts[i].x_m);
  st.y_m = pts[i].y_m + a * (pts[i + 1].y_m - pts[i].y_m);
  velocity(i, st);
  return st;
}

std::vector<PersonState> EthUcyReplay::statesAt(TimeNs t_ns) const {
  std::vector<PersonState> out;
  for (const PersonTrack& track : tracks_)
    if (auto st = stateOf(track, t_ns)) out.push_back(*st);
  return out;
}

std::optional<PersonState> EthUcyReplay::stateAt(int id, TimeNs t_ns) const {
  const auto it = std::lower_bound(tracks_.begin(), tracks_.end(), id,
                                   [](const PersonTrack& p, int x) { return p.id < x; });
  if (it == tracks_.end() || it->id != id) return std::nullopt;
  return stateOf(*it, t_ns);
}

}  // namespace leash::recorded

#pragma once
/// @file ethucy.h
/// Reader and replay of the ETH/UCY pedestrian trajectory files (ETH BIWI "eth", "hotel"; UCY "zara",
/// "univ"), in the common redistribution's TSV layout: one row `frame ped_id x y` per person per
/// annotation step, whitespace separated, rows sorted by frame, `ped_id` written as a float (`1.0`),
/// positions on the ground plane in metres.
///
/// Time: a row's file time is `frame / frame_step * frame_period_s` (so frame 0 is file time 0). Rows
/// with a file time outside [time_window_start_s, time_window_end_s] are dropped, and the kept rows are
/// placed on the simulated clock at `t = file_time - time_window_start_s + time_offset_s`.
/// Position: the file's (x, y) is rotated counter-clockwise by `rotation_deg` about the file origin,
/// then translated by (translation_x_m, translation_y_m): p_W = R(rotation) * p_file + translation.
///
/// Window: it must hold at least one row and must not end after the file's last row (a window past
/// the end would replay a crowd that thins out to nobody without a word); a negative end replays to
/// the end of the file. A window may start before the first row (people appear when their rows begin).
/// Range: every row's file time and every replayed time lie within +-kEthUcyMaxTimeS (1e9 s, about 31
/// years), so times stay exact on the int64 ns clock; positions within 1e6 m of the file origin.
///
/// The frame period is not stored in the files and differs between them (0.4 s per step for hotel,
/// zara and univ; about 0.667 s for the resampled biwi_eth file), so it has no default: a Params with
/// `frame_period_s` left at 0 does not validate.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "leash/core/params.h"
#include "leash/core/time.h"

namespace leash::recorded {

/// Largest |file time|, |time offset| and window bound a replay accepts [s] (the int64 ns clock ends
/// at 9.2e9 s; the margin keeps sums of these times exact).
inline constexpr double kEthUcyMaxTimeS = 1e9;
/// Largest |x| and |y| of a row [m].
inline constexpr double kEthUcyMaxPositionM = 1e6;

/// How an ETH/UCY file is read and placed in the world.
struct EthUcyParams {
  double frame_period_s = 0.0;     //!< seconds per annotation step (no default: set it per file)
  int frame_step = 10;             //!< frame-number increment of one annotation step
  double time_offset_s = 0.0;      //!< simulated time of the window start [s]
  double rotation_deg = 0.0;       //!< counter-clockwise rotation file -> world [deg]
  double translation_x_m = 0.0;    //!< world x of the file origin [m]
  double translation_y_m = 0.0;    //!< world y of the file origin [m]
  double time_window_start_s = 0.0;  //!< first file time kept [s]
  double time_window_end_s = -1.0;   //!< last file time kept [s]; negative: to the end of the file
  double max_gap_s = -1.0;  //!< longest time between two rows of a person that is interpolated [s]

  template <class V>
  void visit(V& v) {
    v.field("frame_period_s", frame_period_s,
            "seconds per annotation step of this file (0.4 for hotel/zara/univ, about 0.667 for biwi_eth); "
            "required, there is no default",
            params::greaterThan(0.0).req());
    v.field("frame_step", frame_step,
            "increment of the file's frame numbers per annotation step (10 in the ETH/UCY files)",
            params::atLeast(1));
    v.field("time_offset_s", time_offset_s,
            "simulated time at which the window start (time_window_start_s) is replayed [s]",
            params::inRange(-kEthUcyMaxTimeS, kEthUcyMaxTimeS));
    v.field("rotation_deg", rotation_deg,
            "counter-clockwise rotation of the file's x/y axes into the world frame [deg]",
            params::inRange(-360.0, 360.0));
    v.field("translation_x_m", translation_x_m, "world x of the file's origin, after rotation [m]",
            params::inRange(-kEthUcyMaxPositionM, kEthUcyMaxPositionM));
    v.field("translation_y_m", translation_y_m, "world y of the file's origin, after rotation [m]",
            params::inRange(-kEthUcyMaxPositionM, kEthUcyMaxPositionM));
    v.field("time_window_start_s", time_window_start_s,
            "rows with file time (frame / frame_step * frame_period_s) before this are dropped [s]; the window "
            "must hold at least one row",
            params::inRange(0.0, kEthUcyMaxTimeS));
    v.field("time_window_end_s", time_window_end_s,
            "rows with file time after this are dropped [s]; negative keeps everything to the end; at most the "
            "file's last row time (a window running past the end of the file is an error)",
            params::atMost(kEthUcyMaxTimeS));
    v.field("max_gap_s", max_gap_s,
            "two consecutive rows of a person further apart than this are not interpolated: the person is "
            "absent in between [s]; negative interpolates across every gap",
            params::atMost(kEthUcyMaxTimeS));
  }
  /// Field bounds, then: a non-negative time_window_end_s must not be before time_window_start_s.
  /// @throws ParamError naming the field.
  void validate() const;
};

/// One row of a person's track, transformed: simulated time and world position.
struct TrackPoint {
  TimeNs t_ns = 0;      //!< simulated time of the row [ns]
  std::int64_t frame = 0;  //!< the row's frame number in the file
  double x_m = 0.0;     //!< world x [m]
  double y_m = 0.0;     //!< world y [m]
};

/// All kept rows of one person, in increasing time.
struct PersonTrack {
  int id = 0;                       //!< the file's ped_id
  std::vector<TrackPoint> points;   //!< at least one point, strictly increasing t_ns
};

/// Reads an ETH/UCY file and returns one track per person with at least one row in the time window,
/// sorted by id. Blank lines are skipped.
/// @throws ParamError if `params` does not validate.
/// @throws InputError "PATH: cannot open ETH/UCY trajectory file" if the file cannot be read;
///   "PATH:LINE: expected 4 numbers 'frame ped_id x y', got 'TEXT'" for a malformed row;
///   "PATH:LINE: non-finite number in 'TEXT'" for nan/inf;
///   "PATH:LINE: expected an integer frame and ped_id, got 'TEXT'" for fractional ones;
///   "PATH:LINE: person ID frame F is not after its previous frame G (line L)" when a person's frames
///   do not increase; "PATH: no trajectory rows" for a file without rows;
///   "PATH:LINE: frame F is at file time T s (...), beyond the 1e9 s (about 31 years) a replay can place
///   on the simulated clock"; "PATH:LINE: position (X, Y) is beyond 1e6 m of the file origin";
///   "PATH:LINE: person ID frame F lands on the same simulated nanosecond as its previous frame G (line
///   L): frame_period_s P is too small"; "PATH: no row in the time window [S, E] s (...); the file's rows
///   span file times [A, B] s"; "PATH: the time window [S, E] s runs past the end of the file, whose rows
///   span file times [A, B] s; set time_window_end_s to at most B, or to -1 to replay to the end".
std::vector<PersonTrack> readEthUcy(const std::string& path, const EthUcyParams& params);

/// A person's replayed state at one time, in the world frame.
struct PersonState {
  int id = 0;          //!< the file's ped_id
  double x_m = 0.0;    //!< world x [m]
  double y_m = 0.0;    //!< world y [m]
  double vx_mps = 0.0;  //!< world x velocity [m/s]
  double vy_mps = 0.0;  //!< world y velocity [m/s]
};

/// Replays tracks by linear interpolation between consecutive rows.
///
/// A person exists from its first row's time to its last row's time, inclusive; there is no
/// extrapolation. Between two rows the position is linear in time and the velocity is that segment's
/// constant velocity; at a row's own time the position is the row's exactly and the velocity is that
/// of the segment starting there (of the segment ending there for the last row; zero for a person with
/// a single row, who exists only at that instant). Gaps: two consecutive rows further apart than
/// `max_gap_s` (when it is non-negative) are not interpolated; the person is absent strictly between
/// them, and the row before the gap gets the velocity of the segment ending there (zero if none).
class EthUcyReplay {
 public:
  /// Takes tracks as readEthUcy returns them. `max_gap_s` as in EthUcyParams (negative: no limit).
  /// @throws std::invalid_argument if a track is empty, its times do not strictly increase, or max_gap_s
  ///   is above kEthUcyMaxTimeS (tracks from readEthUcy and a validated max_gap_s never throw).
  explicit EthUcyReplay(std::vector<PersonTrack> tracks, double max_gap_s = -1.0);

  /// Every person present at `t_ns`, sorted by id.
  std::vector<PersonState> statesAt(TimeNs t_ns) const;
  /// Person `id` at `t_ns`, or nullopt if unknown or absent at that time.
  std::optional<PersonState> stateAt(int id, TimeNs t_ns) const;
  /// Earliest first-row time over all people [ns] (0 if there are none).
  TimeNs startTime() const { return start_ns_; }
  /// Latest last-row time over all people [ns] (0 if there are none).
  TimeNs endTime() const { return end_ns_; }
  /// The tracks being replayed, sorted by id.
  const std::vector<PersonTrack>& tracks() const { return tracks_; }

 private:
  std::optional<PersonState> stateOf(const PersonTrack& track, TimeNs t_ns) const;

  std::vector<PersonTrack> tracks_;
  TimeNs max_gap_ns_ = -1;
  TimeNs start_ns_ = 0;
  TimeNs end_ns_ = 0;
};

}  // namespace leash::recorded

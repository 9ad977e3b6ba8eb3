#pragma once
/// @file episode.h
/// Recorded episodes: a folder holding, step by step, everything a `leash::Source` delivered (sensor
/// metadata, commands, odometry, LiDAR scans, depth images, detections, AoA IQ, optional ground
/// truth), written by `EpisodeWriter` and replayed open loop by `RecordedEpisode`, frame for frame
/// identical. The folder layout (format_version 2; version 1 is still read) is documented in
/// datasets/recorded/EPISODE_FORMAT.md; every number reads back bit-identical.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "leash/core/messages.h"
#include "leash/core/time.h"

namespace leash::recorded {

/// The version of the episode format this library writes. It reads this one and every earlier one
/// (kOldestEpisodeFormatVersion on); version 2 added the base's limits (`sensors.limits`) and the
/// odometry frame's pose in the world (`truth_X_WO`), which a version 1 episode reads as all limits 0
/// and as the identity.
inline constexpr int kEpisodeFormatVersion = 2;
/// The oldest episode format version this library reads.
inline constexpr int kOldestEpisodeFormatVersion = 1;

/// What an episode is and how it was made (episode.json "info").
struct EpisodeInfo {
  std::string name;                 ///< short name, e.g. the scene's
  std::string source;               ///< free text: what produced it ("sim scene door.yaml", "ros1 bag X")
  std::uint64_t seed = 0;           ///< the seed the source ran with (0 for real recordings)
  TimeNs step_ns = 0;               ///< length of one step [ns], > 0
  TimeNs start_ns = 0;              ///< source time before the first step [ns]
  std::optional<std::string> spec;  ///< the resolved spec text, if any
};

/// Writes one episode folder. Call write() once per step in step order, then finish(); without
/// finish() (or if it throws) the folder has no episode.json and readers reject it as incomplete.
/// Not copyable.
class EpisodeWriter {
 public:
  /// Creates (or takes over) `dir` and opens the episode's files. An empty or missing folder is
  /// used as is; an existing episode (holding episode.json or steps.csv) is overwritten: its episode
  /// files are deleted first, episode.json first (other files are left alone).
  /// @throws std::invalid_argument if info.step_ns <= 0 or the suite cannot be stored (non-finite
  ///   numbers, an AoA geometry / schedule the SigMF writer rejects);
  ///   InputError "DIR: exists, is not empty and is not an episode folder; refusing to overwrite it",
  ///   or "PATH: cannot create ...: REASON" when a file or folder cannot be created.
  EpisodeWriter(const std::string& dir, const SensorSuite& suite, const EpisodeInfo& info);
  ~EpisodeWriter();
  EpisodeWriter(const EpisodeWriter&) = delete;
  EpisodeWriter& operator=(const EpisodeWriter&) = delete;

  /// Records step k = stepsWritten(): the command the source was given, the frame it delivered and,
  /// if non-null, the ground truth (either every step has one or none does).
  /// @throws std::invalid_argument if frame.t_ns != start_ns + (k + 1) * step_ns, if ground truth is
  ///   given for some steps only, if a message cannot be stored (camera or AoA sensor not in the suite,
  ///   a mis-sized LiDAR scan or depth image, an AoA cycle of another rate or size, non-finite
  ///   detection values); std::logic_error after finish(); InputError if a file cannot be written.
  ///   After an exception the episode cannot be finished.
  void write(const VelocityCommand& command, const SensorFrame& frame, const GroundTruth* truth);
  /// Closes every file and writes episode.json atomically (temporary file + rename). Idempotent.
  /// @throws InputError if a file cannot be written; std::logic_error if a write() failed before.
  void finish();
  /// Steps written so far.
  std::int64_t stepsWritten() const;
  /// The episode folder.
  const std::string& dir() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Replays an episode folder open loop: commands are ignored, step k returns exactly the recorded
/// SensorFrame of step k (and its GroundTruth if recorded). The constructor reads and checks the
/// metadata, every CSV / JSONL file, the file sizes and the SigMF pair; LiDAR scans and depth images
/// are read when their step is replayed.
///
/// Errors: every missing, truncated or malformed file is an InputError "PATH[:LINE]: what is wrong"
/// (PATH = the folder joined with the file's relative path), thrown by the constructor, or by step()
/// for a PCD or depth file whose contents are corrupt; never a crash. Exact texts in EPISODE_FORMAT.md
/// and the tests, e.g. "DIR: not a complete episode: episode.json is missing (the writer did not finish)".
class RecordedEpisode : public leash::Source {
 public:
  /// Opens and checks the episode folder `dir`. Throws InputError (see the class comment).
  explicit RecordedEpisode(const std::string& dir);
  ~RecordedEpisode() override;
  RecordedEpisode(const RecordedEpisode&) = delete;
  RecordedEpisode& operator=(const RecordedEpisode&) = delete;

  /// The recorded sensor suite.
  const SensorSuite& sensors() const override;
  /// The recorded step length [ns].
  TimeNs stepNs() const override;
  /// start_ns + stepIndex() * step_ns [ns].
  TimeNs now() const override;
  /// True once every recorded step was replayed.
  bool done() const override;
  /// Always false: a recording ignores commands.
  bool closedLoop() const override { return false; }
  /// True if the episode holds ground truth.
  bool hasGroundTruth() const override;
  /// Replays the next step: `frame` = the recorded frame (command ignored), `*truth` = the recorded
  /// ground truth if `truth` is non-null and the episode has it (left untouched otherwise).
  /// @throws std::logic_error if done(); InputError for a corrupt PCD or depth file.
  void step(const VelocityCommand& command, SensorFrame& frame, GroundTruth* truth) override;

  /// The episode's info block.
  const EpisodeInfo& info() const;
  /// Number of recorded steps.
  std::int64_t numSteps() const;
  /// Steps replayed so far (the index of the next step).
  std::int64_t stepIndex() const;
  /// The command recorded for step `step`. Throws std::out_of_range if step is not in [0, numSteps()).
  const VelocityCommand& recordedCommand(std::int64_t step) const;
  /// Restarts the replay at step 0.
  void rewind();
  /// The episode folder as given.
  const std::string& dir() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace leash::recorded

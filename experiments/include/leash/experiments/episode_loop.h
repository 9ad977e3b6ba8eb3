#pragma once
/// @file episode_loop.h
/// The one episode loop every kind that moves a robot uses (run, record, replay): the source steps,
/// the pipeline answers, the observers take the step (statistics, logs, the episode writer).
///
/// Order within step k (from 0): the source applies the command the pipeline gave after step k - 1
/// (before step 0: the command it gave on the source's initial state) and delivers frame k with the
/// truth at its end; the pipeline processes frame k (its truth for the oracles); every observer gets
/// the step. A recording (open loop) ignores commands; the pipeline still runs on its frames.

#include <cstdint>
#include <vector>

#include "leash/core/messages.h"
#include "leash/pipeline/pipeline.h"

namespace leash::experiments {

/// Everything about one step an observer may look at; valid during the onStep call only.
struct StepRecord {
  std::int64_t index = 0;                  ///< step number from 0
  double step_s = 0.0;                     ///< the step's length [s]
  const VelocityCommand& command;          ///< the command the source was given for this step
  const SensorFrame& frame;                ///< what the source delivered (truth fields intact)
  const GroundTruth* truth;                ///< the state at the step's end; null without ground truth
  const pipeline::Pipeline& pipeline;      ///< the pipeline after it processed the frame
};

/// Something that takes every step: metrics, logs, the episode writer.
class StepObserver {
 public:
  virtual ~StepObserver() = default;
  virtual void onStep(const StepRecord& step) = 0;
};

/// Runs `source` to its end through `pipeline`, calling every observer at every step, in order.
/// Returns the number of steps. Exceptions of the source, the pipeline or an observer propagate.
std::int64_t runEpisode(Source& source, pipeline::Pipeline& pipeline, const std::vector<StepObserver*>& observers);

}  // namespace leash::experiments

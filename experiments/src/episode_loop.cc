#include "leash/experiments/episode_loop.h"

namespace leash::experiments {

std::int64_t runEpisode(Source& source, pipeline::Pipeline& pipeline, const std::vector<StepObserver*>& observers) {
  GroundTruth truth;
  SensorFrame frame;
  frame.t_ns = source.now();
  VelocityCommand command = pipeline.step(frame, source.currentTruth(truth) ? &truth : nullptr);
  const bool with_truth = source.hasGroundTruth();
  const double step_s = nsToSeconds(source.stepNs());
  std::int64_t k = 0;
  for (; !source.done(); ++k) {
    const VelocityCommand applied = command;
    source.step(applied, frame, with_truth ? &truth : nullptr);
    command = pipeline.step(frame, with_truth ? &truth : nullptr);
    const StepRecord record{k, step_s, applied, frame, with_truth ? &truth : nullptr, pipeline};
    for (StepObserver* o : observers) o->onStep(record);
  }
  return k;
}

}  // namespace leash::experiments

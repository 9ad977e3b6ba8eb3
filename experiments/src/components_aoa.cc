// The built-in AoA estimators (components.h): the paper's MUSIC pipeline, azimuth-elevation MUSIC and the
// classic baselines, each with its own Params, built for the AoA sensor of the run's suite.
#include "leash/aoa/azel_music.h"
#include "leash/aoa/candidates.h"
#include "leash/aoa/music_estimator.h"
#include "leash/baselines/aoa/classic_estimators.h"
#include "leash/experiments/components.h"

namespace leash::experiments {

ComponentRegistry<aoa::Estimator>& registryOf(const aoa::Estimator*) {
  static ComponentRegistry<aoa::Estimator> r = [] {
    ComponentRegistry<aoa::Estimator> reg("estimator");
    reg.add<aoa::MusicParams>(
        "music",
        "MUSIC pipeline chosen by front_end / correlation / smoothing; defaults = the paper's method (tone front end, "
        "dual-channel cyclic correlation, phase-mode forward-backward smoothing)",
        [](const aoa::MusicParams& p, const ComponentContext& c) {
          return std::make_unique<aoa::MusicEstimator>(p, aoa::setupOf(c.suite.aoa), "music");
        });
    reg.add<aoa::AzelMusicParams>(
        "azel_music",
        "azimuth-elevation MUSIC: element-space manifold with elevation, joint coarse grid then refinement, on the "
        "tone front end with the cyclic correlation; reports the elevation (beyond the paper)",
        [](const aoa::AzelMusicParams& p, const ComponentContext& c) {
          return std::make_unique<aoa::AzelMusicEstimator>(p, aoa::setupOf(c.suite.aoa));
        });
    reg.add<aoa::CandidatesParams>(
        "candidates",
        "azimuth-elevation MUSIC and the paper's smoothed MUSIC merged into one candidate list, the first chosen by "
        "a two-elevation fit and the known walls (beyond the paper)",
        [](const aoa::CandidatesParams& p, const ComponentContext& c) {
          return std::make_unique<aoa::CandidatesEstimator>(p, aoa::setupOf(c.suite.aoa));
        });
    reg.add<baselines::aoa::PlainMusicParams>(
        "plain_music", "the paper's baseline: element-space MUSIC, product front end (eq. 1), sample covariance",
        [](const baselines::aoa::PlainMusicParams& p, const ComponentContext& c) {
          return baselines::aoa::makePlainMusic(p, aoa::setupOf(c.suite.aoa));
        });
    reg.add<baselines::aoa::BartlettParams>(
        "bartlett", "delay-and-sum (Bartlett) beamformer on the product-front-end sample covariance",
        [](const baselines::aoa::BartlettParams& p, const ComponentContext& c) {
          return baselines::aoa::makeBartlett(p, aoa::setupOf(c.suite.aoa));
        });
    reg.add<baselines::aoa::MvdrParams>(
        "mvdr", "Capon / MVDR beamformer (diagonally loaded) on the product-front-end sample covariance",
        [](const baselines::aoa::MvdrParams& p, const ComponentContext& c) {
          return baselines::aoa::makeMvdr(p, aoa::setupOf(c.suite.aoa));
        });
    return reg;
  }();
  return r;
}

}  // namespace leash::experiments

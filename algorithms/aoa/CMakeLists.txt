# leash_aoa: the paper's AoA estimator (tone front end, dual-channel cyclic correlation, phase-mode
# forward-backward smoothing, MUSIC) and its building blocks, azimuth-elevation MUSIC, the estimator registry, the median filter.
leash_add_library(aoa
  SOURCES
    src/azel_music.cc
    src/candidates.cc
    src/bias_table.cc
    src/covariance.cc
    src/estimator.cc
    src/median_filter.cc
    src/music.cc
    src/music_estimator.cc
    src/phase_mode.cc
    src/snapshots.cc
    src/tone.cc
  PUBLIC_DEPS leash::core)

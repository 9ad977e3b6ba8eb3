leash_add_test(test_aoa
  SOURCES
    alloc_counter.cc
    synth.cc
    test_candidates.cc
    test_estimator_params.cc
    test_median_filter.cc
    test_phase_mode.cc
    test_snapshots.cc
    test_burst_rejection.cc
    test_music.cc
  DEPS leash::aoa)

# leash_baselines_aoa: classic estimators the paper is compared against (plain MUSIC, Bartlett, MVDR).
leash_add_library(baselines_aoa
  SOURCES
    src/classic_estimators.cc
  PUBLIC_DEPS leash::aoa)

# leash_pipeline: the leader-following pipeline (tracker -> follow set-point -> local planner at their
# rates, truth scrubbed from every message the components see) and the oracle components.
leash_add_library(pipeline
  SOURCES
    src/oracles.cc
    src/pipeline.cc
  PUBLIC_DEPS leash::core leash::tracking leash::navigation)

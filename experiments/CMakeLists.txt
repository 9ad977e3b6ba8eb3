# leash_experiments: spec parsing + validation + overrides, sweeps, worker-process runner, results store,
# and the experiment kinds that wire sources, algorithms and metrics together. Boost (header-only, the gate's
# distributions) only in the build: the installed package does not need it.
if(TARGET Boost::boost)
  set(LEASH_EXPERIMENTS_BOOST Boost::boost)
else()
  set(LEASH_EXPERIMENTS_BOOST Boost::headers)
endif()
leash_add_library(experiments
  SOURCES
    src/aoa_experiment.cc
    src/components.cc
    src/components_aoa.cc
    src/context.cc
    src/episode_loop.cc
    src/export_ompl.cc
    src/follow_experiment.cc
    src/gate.cc
    src/gate_stats.cc
    src/kind.cc
    src/merge.cc
    src/observers.cc
    src/params_io.cc
    src/process.cc
    src/results_store.cc
    src/bounded_read.cc
    src/runner.cc
    src/scene_experiment.cc
    src/spec.cc
  PUBLIC_DEPS leash::core leash::aoa leash::sim leash::pipeline leash::metrics leash::recorded yaml-cpp
              nlohmann_json::nlohmann_json
  PRIVATE_DEPS leash::baselines_aoa leash::baselines_tracking leash::baselines_navigation SQLite::SQLite3
               $<BUILD_INTERFACE:${LEASH_EXPERIMENTS_BOOST}>)
# What a run's context records of the build: runtime numbers of builds that differ in these are not
# comparable (the sanitizers slow the tracker about six times more than the AoA cycle).
if(LEASH_SANITIZE AND LEASH_FUZZ)
  set(LEASH_SANITIZERS_TEXT "address,undefined,fuzzer-instrumented")
elseif(LEASH_SANITIZE)
  set(LEASH_SANITIZERS_TEXT "address,undefined")
else()
  set(LEASH_SANITIZERS_TEXT "none")
endif()
target_compile_definitions(leash_experiments PRIVATE
  LEASH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  LEASH_BUILD_TYPE="${CMAKE_BUILD_TYPE}"
  LEASH_COMPILER="${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}"
  LEASH_SANITIZERS="${LEASH_SANITIZERS_TEXT}"
  LEASH_CONFIGURE_GIT_SHA="${LEASH_CONFIGURE_GIT_SHA}"
  LEASH_VERSION="${PROJECT_VERSION}")

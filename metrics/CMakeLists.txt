# leash_metrics: metric registry, aggregation over seeds, AoA error metrics and Cramer-Rao bound,
# runtime metrics. Depends on core only (never on algorithms/ or datasets/). Boost.Math is header-only and
# private: the installed package does not need Boost (BUILD_INTERFACE).
if(TARGET Boost::boost)
  set(LEASH_METRICS_BOOST Boost::boost)
else()
  set(LEASH_METRICS_BOOST Boost::headers)
endif()
leash_add_library(metrics
  SOURCES
    src/aoa_metrics.cc
    src/follow_metrics.cc
    src/registry.cc
    src/runtime_metrics.cc
    src/scene_metrics.cc
    src/seed_stats.cc
    src/tracking_metrics.cc
  PUBLIC_DEPS leash::core
  PRIVATE_DEPS $<BUILD_INTERFACE:${LEASH_METRICS_BOOST}>)

#pragma once
/// @file export_ompl.h
/// `leash export --ompl DIR OUT.db`: a planner comparison (a results folder of kind follow, one variant per
/// planner configuration) as an OMPL benchmark database, the SQLite file `ompl_benchmark_statistics` writes
/// from OMPL's benchmark logs and Planner Arena reads.
///
/// Mapping (README "Exporting to Planner Arena"):
/// - `experiments`: one row per case (OMPL's experiment is one problem): name = case, totaltime = the
///   case's run wall seconds summed, timelimit = scene.duration_s [s], memorylimit = 0 (none), runcount =
///   runs per planner, version = "leash VERSION", hostname, cpuinfo, date = the sweep's start, seed = the
///   first seed, setup = JSON {experiment, case, params, git_sha, build_type};
/// - `plannerConfigs`: one row per (variant, pipeline configuration): name = variant, settings = the run's
///   typed `pipeline` section as JSON (tracker, set point, planner);
/// - `runs`: one row per run: id, experimentid, plannerid, then seed INTEGER, solved BOOLEAN (the `success`
///   metric), status ENUM (enum `status`: 0 success, 1 collision, 2 missed the set point, 3 run failed),
///   time REAL (median planner call time [s], runtime_planner_p50_ms / 1000), then every metric of the folder
///   as a REAL column of its own name (NULL where a run lacks it);
/// - `progress`: per run, from its trajectories.csv: time [s], leader_distance_m, clearance_static_m,
///   clearance_people_m (NULL where not finite); none for runs written without logs;
/// - `enums`: (status, value, description).

#include <cstdint>
#include <string>

namespace leash::experiments {

/// Largest trajectories.csv the export reads [bytes].
inline constexpr std::uintmax_t kMaxTrajectoryBytes = std::uintmax_t{64} << 20;

/// What an export wrote.
struct OmplExportCounts {
  std::size_t experiments = 0, planner_configs = 0, runs = 0, progress_rows = 0;
};

/// Writes the OMPL benchmark database of results folder `dir` to `out_db` (through a temporary file in the
/// same folder and a rename; an existing SQLite file there is replaced). Throws InputError for a folder
/// readResultsFolder refuses, a folder not of kind follow, a run configuration without a `pipeline`
/// section, a metric name that is no SQL column name or clashes with OMPL's columns, a malformed or
/// oversized trajectories.csv (naming file and line), an `out_db` that is a folder or a file that is not
/// an SQLite database, or one that cannot be created.
OmplExportCounts exportOmpl(const std::string& dir, const std::string& out_db);

}  // namespace leash::experiments

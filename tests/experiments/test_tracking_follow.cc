// The paper's tracker in closed loop: with three people side by side (the leader in the middle, the
// paper's leader selection), it locks the leader, not a bystander, and keeps it while the robot follows.
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "leash/experiments/kind.h"
#include "leash/experiments/spec.h"

namespace fs = std::filesystem;

namespace leash::experiments {
namespace {

TEST(PaperTrackerLong, LocksTheLeaderAmongThreePeopleInClosedLoop) {
  const fs::path dir = fs::temp_directory_path() / ("leash_track_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "run");
  const fs::path spec = dir / "spec.yaml";
  std::ofstream(spec) << "experiment: track_smoke\nkind: follow\ndescription: smoke\nseeds: {start: 1, count: 1}\n"
                         "cases:\n  three:\n    description: three people\n    set: {scene_file: "
                      << LEASH_SOURCE_DIR << "/experiments/specs/scenes/leader_selection.yaml, scene.duration_s: 10}\n"
                      << "pipeline:\n  tracker: {type: paper}\n  planner: {type: beacon_only}\n"
                         "  follow: {type: paper, paper: {distance_m: 1.5, angle_deg: 180}}\n"
                         "  rates: {tracker_hz: 10, planner_hz: 50}\noutput:\n  write_logs: true\n";
  const Spec s = loadSpec(spec.string(), {});
  const auto cases = resolveCases(s);
  ASSERT_EQ(cases.size(), 1u);
  RunRequest req;
  req.experiment = s.experiment;
  req.case_name = cases[0].case_name;
  req.variant = cases[0].variant;
  req.seed = s.seeds.start;
  req.body = cases[0].body;
  req.origins = cases[0].origins;
  req.run_dir = (dir / "run").string();
  KindRegistry::builtin().get(s.kind, "test").run(req);

  // estimates.csv: t_s,state,has_position,est_x_m,est_y_m,...,true_x_m,true_y_m,... (the leader's truth).
  std::ifstream in(dir / "run" / "estimates.csv");
  std::string line;
  std::getline(in, line);
  int rows = 0, locked = 0, on_leader = 0;
  double first_lock_s = -1;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) f.push_back(c);
    ASSERT_GE(f.size(), 9u) << line;
    ++rows;
    if (f[1] != "locked") continue;
    ++locked;
    if (first_lock_s < 0) first_lock_s = std::stod(f[0]);
    const double err = std::hypot(std::stod(f[3]) - std::stod(f[7]), std::stod(f[4]) - std::stod(f[8]));
    // Bystanders stand 1 m beside the leader: within 0.5 m is on the leader.
    on_leader += err < 0.5;
  }
  EXPECT_GT(rows, 400);
  EXPECT_GE(first_lock_s, 0.0);
  EXPECT_LT(first_lock_s, 2.0);
  EXPECT_EQ(on_leader, locked);
  EXPECT_GT(locked, rows * 8 / 10);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace leash::experiments

// The `leash` command line: run, validate, list, report, record (DESIGN.md "Command line").
// Exit codes: 0 success, 1 some runs failed (results still written), 2 bad input or usage.

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "leash/aoa/estimator.h"
#include "leash/baselines/aoa/classic_estimators.h"
#include "leash/core/error.h"
#include "leash/experiments/context.h"
#include "leash/experiments/kind.h"
#include "leash/experiments/runner.h"
#include "leash/experiments/spec.h"
#include "leash/metrics/registry.h"

namespace ex = leash::experiments;

namespace {

std::string joinArgs(int argc, char** argv) {
  std::string s;
  for (int i = 0; i < argc; ++i) s += (i ? " " : "") + std::string(argv[i]);
  return s;
}

int listCommand(const std::string& fields_of) {
  const ex::KindRegistry kinds = ex::KindRegistry::builtin();
  if (!fields_of.empty()) {
    const ex::ExperimentKind& kind = kinds.get(fields_of, "--fields");
    std::printf("Fields of kind %s (YAML path, type, default, constraint, meaning):\n", kind.name().c_str());
    for (const auto& f : kind.fields())
      std::printf("  %-48s %-22s %-14s %-26s %s\n", f.path.c_str(), f.type.c_str(), f.default_value.c_str(),
                  f.constraint.c_str(), f.doc.c_str());
    return 0;
  }
  std::printf("Experiment kinds (spec `kind:`; `leash list --fields KIND` lists every field):\n");
  for (const auto* k : kinds.all()) std::printf("  %-20s %s\n", k->name().c_str(), k->description().c_str());
  leash::aoa::EstimatorRegistry est;
  leash::aoa::registerEstimators(est);
  leash::baselines::aoa::registerBaselineEstimators(est);
  std::printf("\nAoA estimators (spec `estimator.type:`):\n");
  for (const auto& n : est.names()) std::printf("  %-20s %s\n", n.c_str(), est.description(n).c_str());
  std::printf("\nScenarios: the RF scene of `kind: aoa` is the `scenario:` section (see --fields aoa).\n");
  const auto reg = leash::metrics::defaultRegistry();
  std::printf("\nMetrics (name, unit, better, aggregation over seeds, meaning):\n");
  for (const auto& m : reg.all())
    std::printf("  %-28s %-7s %-7s %-7s %s%s\n", m.name.c_str(), m.unit.c_str(), leash::metrics::toString(m.better).c_str(),
                leash::metrics::toString(m.aggregation).c_str(), m.description.c_str(), m.runtime ? " [runtime]" : "");
  return 0;
}

int reportCommand(const std::string& dir) {
  if (!std::filesystem::exists(dir + "/summary.json"))
    throw leash::InputError(dir + ": not a complete results folder (no summary.json)");
  const char* py_env = std::getenv("LEASH_PYTHON");
  const std::string python = py_env ? py_env : "/usr/bin/python3";
  const std::string script = ex::sourceDir() + "/reports/report.py";
  if (!std::filesystem::exists(script)) throw leash::InputError(script + ": report script not found");
  const std::string cmd = "'" + python + "' '" + script + "' '" + dir + "'";
  std::fflush(stdout);
  const int rc = std::system(cmd.c_str());
  if (rc != 0) {
    std::fprintf(stderr, "leash: report generation failed (%s exited with %d)\n", script.c_str(), rc);
    return 1;
  }
  return 0;
}

int recordCommand(const std::string& spec_file, const std::vector<std::string>& sets, const std::string& out_dir,
                  const std::string& only_case) {
  const ex::KindRegistry kinds = ex::KindRegistry::builtin();
  const ex::Spec spec = ex::loadSpec(spec_file, sets);
  const auto cases = ex::validateSpec(spec, kinds);
  const ex::ExperimentKind& kind = kinds.get(spec.kind, spec.origins.locate("kind"));
  int written = 0;
  std::vector<std::string> done;
  for (const auto& vc : cases) {
    if (!only_case.empty() && vc.resolved.case_name != only_case) continue;
    if (std::find(done.begin(), done.end(), vc.resolved.case_name) != done.end()) continue;  // first variant only
    done.push_back(vc.resolved.case_name);
    ex::RunRequest req;
    req.experiment = spec.experiment;
    req.case_name = vc.resolved.case_name;
    req.variant = vc.resolved.variant;
    req.seed = spec.seeds.start;
    req.body = vc.resolved.body;
    req.origins = vc.resolved.origins;
    req.spec_dir = spec.dir;
    req.run_dir = out_dir;
    kind.record(req, out_dir);
    std::printf("leash: recorded case %s (seed %lld) into %s\n", req.case_name.c_str(),
                static_cast<long long>(req.seed), out_dir.c_str());
    ++written;
  }
  if (written == 0) throw leash::InputError("--case " + only_case + ": no such case in " + spec_file);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"leash: benchmark and evaluation harness for obstacle-avoidant leader following"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "leash " LEASH_VERSION);

  std::string spec_file, out_dir, seeds, shard, report_dir, fields_of, only_case;
  std::vector<std::string> sets;
  int jobs = 0;
  bool no_progress = false;

  CLI::App* run = app.add_subcommand("run", "run a spec's sweep and write a results folder");
  run->add_option("spec", spec_file, "experiment spec (YAML)")->required();
  run->add_option("--out", out_dir, "results folder (default results/<experiment>)");
  run->add_option("--set", sets, "override a spec field: dotted.path=value (repeatable)");
  run->add_option("--seeds", seeds, "N seeds, or START:COUNT");
  run->add_option("--jobs", jobs, "worker processes at once (default: all cores)")->check(CLI::NonNegativeNumber);
  run->add_option("--shard", shard, "run only shard K of N: K/N");
  run->add_flag("--no-progress", no_progress, "no progress bar even on a terminal");

  CLI::App* validate = app.add_subcommand("validate", "parse and validate a spec (exit 0, or 2 with the error)");
  validate->add_option("spec", spec_file, "experiment spec (YAML)")->required();
  validate->add_option("--set", sets, "override a spec field: dotted.path=value (repeatable)");

  CLI::App* list = app.add_subcommand("list", "registered kinds, estimators, scenarios and metrics");
  list->add_option("--fields", fields_of, "list every spec field of this experiment kind");

  CLI::App* report = app.add_subcommand("report", "write DIR/report/index.html from a results folder");
  report->add_option("dir", report_dir, "results folder")->required();

  CLI::App* record = app.add_subcommand("record", "write what a spec's simulated sources produce as recordings");
  record->add_option("spec", spec_file, "experiment spec (YAML)")->required();
  record->add_option("--out", out_dir, "output folder")->required();
  record->add_option("--set", sets, "override a spec field: dotted.path=value (repeatable)");
  record->add_option("--case", only_case, "record only this case (default: every case)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }

  try {
    if (*run) {
      ex::RunOptions opt;
      opt.out_dir = out_dir;
      opt.jobs = jobs;
      opt.command_line = joinArgs(argc, argv);
      opt.progress = no_progress ? 0 : -1;
      if (!shard.empty()) ex::parseShard(shard, opt.shard_index, opt.shard_count);
      const ex::Spec spec = ex::loadSpec(spec_file, sets, seeds);
      return ex::runSpec(spec, ex::KindRegistry::builtin(), opt, std::cout);
    }
    if (*validate) {
      const ex::Spec spec = ex::loadSpec(spec_file, sets);
      const auto cases = ex::validateSpec(spec, ex::KindRegistry::builtin());
      std::printf("%s: valid (%zu cases x variants, %d seeds from %lld)\n", spec_file.c_str(), cases.size(),
                  spec.seeds.count, static_cast<long long>(spec.seeds.start));
      return 0;
    }
    if (*list) return listCommand(fields_of);
    if (*report) return reportCommand(report_dir);
    if (*record) return recordCommand(spec_file, sets, out_dir, only_case);
  } catch (const leash::InputError& e) {
    std::fprintf(stderr, "leash: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "leash: internal error: %s\n", e.what());
    return 3;
  }
  return 0;
}

#include "leash/experiments/runner.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <sstream>
#include <thread>

#include "leash/core/error.h"
#include "leash/core/stopwatch.h"
#include "leash/experiments/context.h"
#include "leash/experiments/json_text.h"
#include "leash/experiments/results_store.h"
#include "leash/metrics/registry.h"
#include "leash/metrics/seed_stats.h"

namespace fs = std::filesystem;

namespace leash::experiments {
namespace {

struct Job {
  std::size_t index = 0;  ///< position in the unsharded sweep (pair * seeds + seed offset)
  std::size_t pair = 0;   ///< index into the validated cases
  const ValidatedCase* vc = nullptr;
  std::int64_t seed = 0;
  std::string run_dir;
};

/// A job being executed: when it started and its typed configuration (for results.sqlite).
struct Running {
  Job job;
  std::string started_at;
  std::string params_json;
};

struct Finished {
  Job job;
  StoredRun run;
};

std::string fmtDuration(double s) {
  if (!std::isfinite(s) || s < 0) return "--:--";
  const long t = std::lround(s);
  char buf[32];
  if (t >= 3600) std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", t / 3600, (t / 60) % 60, t % 60);
  else std::snprintf(buf, sizeof buf, "%02ld:%02ld", t / 60, t % 60);
  return buf;
}

class Progress {
 public:
  Progress(std::size_t total, bool bar) : total_(total), bar_(bar), start_(std::chrono::steady_clock::now()) {}
  void update(std::size_t done, std::size_t failed, std::size_t running) {
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const double remaining = done > 0 ? elapsed / static_cast<double>(done) * static_cast<double>(total_ - done) : NAN;
    if (bar_) {
      const int width = 28;
      const int filled = total_ ? static_cast<int>(width * done / total_) : width;
      std::string b(filled, '=');
      if (filled < width) b += '>' + std::string(width - filled - 1, ' ');
      std::fprintf(stderr, "\r[%s] %zu/%zu runs  %zu failed  %zu running  %s elapsed  %s left ", b.c_str(), done,
                   total_, failed, running, fmtDuration(elapsed).c_str(), fmtDuration(remaining).c_str());
      if (done == total_) std::fprintf(stderr, "\n");
      std::fflush(stderr);
    } else if (done == total_ || done * 10 / std::max<std::size_t>(total_, 1) != last_decile_) {
      last_decile_ = done * 10 / std::max<std::size_t>(total_, 1);
      std::fprintf(stderr, "leash: %zu/%zu runs done, %zu failed, %s elapsed\n", done, total_, failed,
                   fmtDuration(elapsed).c_str());
    }
  }

 private:
  std::size_t total_;
  bool bar_;
  std::chrono::steady_clock::time_point start_;
  std::size_t last_decile_ = 0;
};

// Fault injection for testing the failure path of the runner: LEASH_FAULT_INJECT="case/variant/seed"
// makes that run throw, "case/variant/seed:crash" makes its worker abort (a signal). Never set in normal use.
void injectFault(const Job& job) {
  const char* spec = std::getenv("LEASH_FAULT_INJECT");
  if (!spec) return;
  const std::string id = job.vc->case_name + "/" + job.vc->variant + "/" + std::to_string(job.seed);
  const std::string s = spec;
  if (s == id) throw std::runtime_error("fault injected by LEASH_FAULT_INJECT=" + s);
  if (s == id + ":crash") std::abort();
}

// Executes one job in the current (child) process and writes run.json; never returns.
[[noreturn]] void workerMain(const Job& job, const Spec& spec, const ExperimentKind& kind, const ResolvedCase& rc) {
  const std::string log = job.run_dir + "/log.txt";
  const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd >= 0) {
    dup2(fd, STDOUT_FILENO);
    dup2(fd, STDERR_FILENO);
    ::close(fd);
  }
  nlohmann::json result;
  std::vector<std::string> warnings;
  Stopwatch sw;
  try {
    injectFault(job);
    RunRequest req;
    req.experiment = spec.experiment;
    req.case_name = rc.case_name;
    req.variant = rc.variant;
    req.seed = job.seed;
    req.body = rc.body;
    req.origins = rc.origins;
    req.run_dir = job.run_dir;
    req.warnings = &warnings;
    const MetricValues metrics = kind.run(req);
    result["status"] = "ok";
    result["metrics"] = nlohmann::json::object();
    for (const auto& [k, v] : metrics)
      if (std::isfinite(v)) result["metrics"][k] = v;
  } catch (const std::exception& e) {
    result["status"] = "failed";
    result["error"] = e.what();
    std::fprintf(stderr, "run failed: %s\n", e.what());
  } catch (...) {
    result["status"] = "failed";
    result["error"] = "unknown exception";
  }
  result["warnings"] = warnings;
  result["cpu_s"] = sw.elapsedCpuS();
  result["wall_s"] = sw.elapsedWallS();
  try {
    writeFileAtomic(job.run_dir + "/run.json", dumpJson(result, 2));
  } catch (...) {
    _exit(3);
  }
  std::fflush(stdout);
  std::fflush(stderr);
  _exit(0);
}

StoredRun collect(const Running& r, int wait_status) {
  const Job& job = r.job;
  StoredRun run;
  run.case_name = job.vc->case_name;
  run.variant = job.vc->variant;
  run.seed = job.seed;
  run.params_json = r.params_json;
  run.started_at = r.started_at;
  run.run_dir = job.run_dir;
  std::ifstream in(job.run_dir + "/run.json");
  nlohmann::json j;
  bool parsed = false;
  if (in) {
    try {
      in >> j;
      parsed = true;
    } catch (...) {
    }
  }
  if (!parsed) {
    run.status = "failed";
    if (WIFSIGNALED(wait_status))
      run.error = "worker crashed with signal " + std::to_string(WTERMSIG(wait_status)) + " (" +
                  strsignal(WTERMSIG(wait_status)) + "); see " + job.run_dir + "/log.txt";
    else
      run.error = "worker exited with code " + std::to_string(WEXITSTATUS(wait_status)) + " without a result";
    return run;
  }
  run.status = j.value("status", "failed");
  run.error = j.value("error", "");
  run.cpu_s = j.value("cpu_s", 0.0);
  run.wall_s = j.value("wall_s", 0.0);
  if (j.contains("warnings") && j["warnings"].is_array())
    for (const auto& w : j["warnings"])
      if (w.is_string()) run.warnings.push_back(w.get<std::string>());
  if (j.contains("metrics"))
    for (auto it = j["metrics"].begin(); it != j["metrics"].end(); ++it) run.metrics[it.key()] = it.value().get<double>();
  return run;
}

nlohmann::json statsJson(const metrics::SeedStats& s) {
  auto opt = [](const std::optional<double>& v) -> nlohmann::json { return v ? nlohmann::json(*v) : nlohmann::json(); };
  nlohmann::json j{{"mean", opt(s.mean)}, {"std", opt(s.std)}, {"median", opt(s.median)}, {"p95", opt(s.p95)},
                   {"min", opt(s.min)}, {"max", opt(s.max)}, {"n", s.n}};
  nlohmann::json values = nlohmann::json::array();
  for (const auto& v : s.values) values.push_back(opt(v));
  j["values"] = values;
  j["ci95"] = nlohmann::json::array({opt(s.ci95_lo), opt(s.ci95_hi)});
  return j;
}

/// Top-level names of the kind's sections (its fields without a '.' or '[').
std::vector<std::string> kindSections(const ExperimentKind& kind) {
  std::vector<std::string> out;
  for (const auto& f : kind.fields())
    if (f.path.find_first_of(".[") == std::string::npos) out.push_back(f.path);
  return out;
}

/// An unknown top-level field of the spec, or of an override, suggests the closest framework key or
/// kind section (`seed` -> `seeds`); a case or variant cannot set a framework key.
void checkTopLevelFields(const Spec& spec, const ExperimentKind& kind) {
  const std::vector<std::string> sections = kindSections(kind);
  std::vector<std::string> all = frameworkKeys();
  all.insert(all.end(), sections.begin(), sections.end());
  auto has = [](const std::vector<std::string>& v, const std::string& x) {
    return std::find(v.begin(), v.end(), x) != v.end();
  };
  auto check = [&](const std::string& key, const std::string& location, bool override) {
    if (has(sections, key)) return;
    std::string list;
    for (const auto& a : (override ? sections : all)) list += (list.empty() ? "" : ", ") + a;
    if (override && has(frameworkKeys(), key))
      throw InputError(formatError(location, key, "a case or variant sets only the kind's sections (" + list + ")"));
    std::string msg = "unknown field";
    const std::string near = closestMatch(key, all);
    msg += near.empty() ? "; valid fields here: " + list : "; did you mean " + near + "?";
    throw InputError(formatError(location, key, msg));
  };
  for (const auto& kv : spec.body) check(kv.first.Scalar(), spec.origins.locate(kv.first.Scalar()), false);
  auto topOf = [](const Override& o) { return o.path.substr(0, o.path.find_first_of(".[")); };
  for (const auto& o : spec.cli_sets) check(topOf(o), o.origin, false);
  for (const auto& v : spec.variants)
    for (const auto& o : v.set) check(topOf(o), o.origin, true);
  for (const auto& c : spec.cases)
    for (const auto& o : c.set) check(topOf(o), o.origin, true);
}

std::string caseSuffix(const Spec& spec, const std::string& case_name, const std::string& variant) {
  const bool implicit = spec.cases.size() == 1 && case_name == "default" && variant == "default";
  return implicit ? "" : " (case " + case_name + ", variant " + variant + ")";
}

/// The resolved case of `vc` and its typed configuration as compact JSON.
std::pair<ResolvedCase, std::string> resolveValidated(const Spec& spec, const ExperimentKind& kind,
                                                      const ValidatedCase& vc) {
  ResolvedCase rc = resolveCase(spec, vc.case_index, vc.variant);
  std::string params = dumpJson(kind.validate(rc.body, rc.origins));
  return {std::move(rc), std::move(params)};
}

}  // namespace

void writeFileAtomic(const std::string& path, const std::string& content) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error(path + ": cannot write");
    out << content;
    out.flush();
    if (!out) throw std::runtime_error(path + ": write failed");
  }
  fs::rename(tmp, path);
}

std::string safeName(const std::string& s) {
  std::string out = s;
  for (char& c : out)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '-')) c = '_';
  if (out.empty() || out == "." || out == "..") out = "_" + out;
  return out;
}

std::map<std::string, std::string> contextRows(const nlohmann::json& context, const std::string& experiment,
                                               const nlohmann::json& resolved_spec) {
  std::map<std::string, std::string> ctx;
  for (auto it = context.begin(); it != context.end(); ++it)
    ctx[it.key()] = it->is_string() ? it->get<std::string>() : dumpJson(*it);
  ctx["experiment"] = experiment;
  ctx["spec_json"] = dumpJson(resolved_spec);
  ctx["schema_version"] = std::to_string(kSummarySchemaVersion);
  return ctx;
}

void writeSummary(const std::string& dir, const std::string& experiment, const nlohmann::json& resolved_spec,
                  const nlohmann::json& context, const std::vector<CaseRuns>& cases, const MetricLookup& lookup,
                  ResultsStore& store) {
  nlohmann::json summary;
  summary["schema_version"] = kSummarySchemaVersion;
  summary["experiment"] = experiment;
  summary["spec"] = resolved_spec;
  summary["context"] = context;
  summary["cases"] = nlohmann::json::array();
  nlohmann::json info = nlohmann::json::object();
  std::set<std::string> unregistered;
  for (const CaseRuns& cr : cases) {
    nlohmann::json c;
    c["case"] = cr.case_name;
    c["variant"] = cr.variant;
    c["params"] = cr.params;
    c["seeds"] = static_cast<int>(cr.runs.size());
    nlohmann::json seeds = nlohmann::json::array();
    nlohmann::json warnings = nlohmann::json::array();
    int failed_runs = 0;
    std::set<std::string> names;
    for (const StoredRun* r : cr.runs) {
      seeds.push_back(r->seed);
      if (r->status != "ok") ++failed_runs;
      for (const auto& w : r->warnings) warnings.push_back({{"seed", r->seed}, {"message", w}});
      for (const auto& [k, v] : r->metrics) names.insert(k);
    }
    c["seed_values"] = seeds;
    c["failed_runs"] = failed_runs;
    if (!warnings.empty()) c["warnings"] = warnings;
    c["metrics"] = nlohmann::json::object();
    for (const auto& name : names) {
      std::vector<std::optional<double>> values;
      for (const StoredRun* r : cr.runs) {
        auto it = r->metrics.find(name);
        values.push_back(it == r->metrics.end() ? std::nullopt : std::optional<double>(it->second));
      }
      const std::optional<metrics::MetricInfo> mi = lookup(name);
      const metrics::Interval interval = mi ? metrics::intervalFor(*mi) : metrics::Interval::kStudentT;
      c["metrics"][name] = statsJson(metrics::summarizeSeeds(values, interval));
      if (mi) {
        info[name] = {{"unit", mi->unit}, {"better", metrics::toString(mi->better)},
                      {"aggregation", metrics::toString(mi->aggregation)}, {"description", mi->description},
                      {"runtime", mi->runtime}};
      } else {
        unregistered.insert(name);
      }
    }
    summary["cases"].push_back(c);
  }
  for (auto it = info.begin(); it != info.end(); ++it)
    store.addMetricInfo(it.key(), (*it)["unit"], (*it)["better"], (*it)["aggregation"], (*it)["description"],
                        (*it)["runtime"].get<bool>());
  summary["metrics_info"] = info;
  for (const auto& name : unregistered) std::fprintf(stderr, "leash: warning: metric %s is not registered\n", name.c_str());
  writeFileAtomic(dir + "/summary.json", dumpJson(summary, 2) + "\n");
}

void prepareResultsFolder(const std::string& dir, const std::string& option) {
  std::error_code ec;
  if (fs::exists(dir, ec)) {
    if (!fs::is_directory(dir, ec)) throw InputError(option + " " + dir + ": exists and is not a folder");
    const bool looks_like_results = fs::exists(fs::path(dir) / "summary.json", ec) ||
                                    fs::exists(fs::path(dir) / "results.sqlite", ec) ||
                                    fs::exists(fs::path(dir) / "runs", ec);
    if (!looks_like_results && !fs::is_empty(dir, ec))
      throw InputError(dir + ": output folder is not empty and holds no leash results; choose another " + option);
    // summary.json goes first, so an interrupted re-run never looks complete.
    for (const char* name : {"summary.json", "results.sqlite", "results.sqlite-wal", "results.sqlite-shm", "runs", "report"}) {
      fs::remove_all(fs::path(dir) / name, ec);
      if (ec) throw InputError(option + " " + dir + ": cannot remove the old " + name + ": " + ec.message());
    }
  }
  prepareWritableFolder(dir, option);
}

void prepareWritableFolder(const std::string& dir, const std::string& option) {
  const std::string what = option.empty() ? dir : option + " " + dir;
  std::error_code ec;
  const fs::file_status st = fs::status(dir, ec);
  if (fs::exists(st)) {
    if (!fs::is_directory(st)) throw InputError(what + ": exists and is not a folder");
  } else {
    fs::create_directories(dir, ec);
    if (ec) throw InputError(what + ": cannot create the folder: " + ec.message());
  }
  std::string probe = (fs::path(dir) / ".leash_write_check_XXXXXX").string();
  const int fd = ::mkstemp(probe.data());
  if (fd < 0) throw InputError(what + ": cannot write into the folder: " + std::strerror(errno));
  ::close(fd);
  ::unlink(probe.c_str());
}

int parseJobs(const std::string& text) {
  const bool digits = !text.empty() && text.size() <= 4 &&
                      std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; });
  const int jobs = digits ? std::stoi(text) : 0;
  if (jobs < 1 || jobs > kMaxJobs)
    throw InputError("--jobs " + text + ": expected an integer in [1, " + std::to_string(kMaxJobs) +
                     "] (worker processes at once; without --jobs: one per online core)");
  return jobs;
}

void parseShard(const std::string& text, int& index, int& count) {
  const auto slash = text.find('/');
  bool ok = slash != std::string::npos;
  if (ok) {
    try {
      std::size_t a = 0, b = 0;
      index = std::stoi(text.substr(0, slash), &a);
      count = std::stoi(text.substr(slash + 1), &b);
      ok = a == slash && b == text.size() - slash - 1 && count >= 1 && index >= 1 && index <= count;
    } catch (const std::exception&) {
      ok = false;
    }
  }
  if (!ok) throw InputError("--shard " + text + ": expected K/N with 1 <= K <= N");
}

std::vector<ValidatedCase> validateSpec(const Spec& spec, const KindRegistry& kinds) {
  const ExperimentKind& kind = kinds.get(spec.kind, spec.origins.locate("kind"));
  checkTopLevelFields(spec, kind);
  std::vector<ValidatedCase> out;
  out.reserve(spec.casePairs());
  for (std::size_t i = 0; i < spec.cases.size(); ++i) {
    for (const auto& variant : spec.cases[i].variants) {
      try {
        ResolvedCase rc = resolveCase(spec, i, variant);
        (void)kind.validate(rc.body, rc.origins);
        out.push_back({i, rc.case_name, rc.variant, std::move(rc.params)});
      } catch (const InputError& e) {
        throw InputError(std::string(e.what()) + caseSuffix(spec, spec.cases[i].name, variant));
      }
    }
  }
  return out;
}

int runSpec(const Spec& spec, const KindRegistry& kinds, const RunOptions& options, std::ostream& out) {
  const ExperimentKind& kind = kinds.get(spec.kind, spec.origins.locate("kind"));
  const std::vector<ValidatedCase> cases = validateSpec(spec, kinds);  // bad input fails before any folder exists
  const metrics::MetricRegistry registry = metrics::defaultRegistry();

  const std::string dir = options.out_dir.empty() ? "results/" + safeName(spec.experiment) : options.out_dir;
  const std::string shard = options.shard_count > 1
                                ? std::to_string(options.shard_index) + "/" + std::to_string(options.shard_count)
                                : "";
  const RunContext context = currentContext(options.command_line, shard);

  // Expand and shard.
  std::vector<Job> jobs;
  std::size_t index = 0;
  for (std::size_t pair = 0; pair < cases.size(); ++pair) {
    const ValidatedCase& vc = cases[pair];
    for (std::int64_t s = 0; s < spec.seeds.count; ++s, ++index) {
      if (index % static_cast<std::size_t>(options.shard_count) != static_cast<std::size_t>(options.shard_index - 1))
        continue;
      Job j;
      j.index = index;
      j.pair = pair;
      j.vc = &vc;
      j.seed = spec.seeds.start + s;
      j.run_dir = dir + "/runs/" + safeName(vc.case_name) + "/" + safeName(vc.variant) + "/" + std::to_string(j.seed);
      jobs.push_back(j);
    }
  }

  prepareResultsFolder(dir, "--out");
  const nlohmann::json resolved_spec = yamlToJson(spec.root);
  writeFileAtomic(dir + "/spec.resolved.json", dumpJson(resolved_spec, 2) + "\n");
  ResultsStore store(dir + "/results.sqlite");
  store.setContext(contextRows(context.toJson(), spec.experiment, resolved_spec));

  const int max_jobs = options.jobs > 0 ? options.jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const bool bar = options.progress == 1 || (options.progress == -1 && isatty(STDERR_FILENO));
  Progress progress(jobs.size(), bar);
  std::map<pid_t, Running> running;
  std::vector<Finished> finished;
  finished.reserve(jobs.size());
  std::size_t next = 0, failed = 0;
  // The case being started: resolved once for all its seeds (jobs are in case order).
  const ValidatedCase* current = nullptr;
  std::pair<ResolvedCase, std::string> resolved;
  auto launch = [&] {
    while (next < jobs.size() && static_cast<int>(running.size()) < max_jobs) {
      const Job& job = jobs[next++];
      if (job.vc != current) {
        resolved = resolveValidated(spec, kind, *job.vc);
        current = job.vc;
      }
      fs::create_directories(job.run_dir);
      Running r{job, isoTimeNow(), resolved.second};
      std::fflush(stdout);
      std::fflush(stderr);
      const pid_t pid = fork();
      if (pid < 0) throw std::runtime_error(std::string("fork failed: ") + std::strerror(errno));
      if (pid == 0) workerMain(job, spec, kind, resolved.first);
      running.emplace(pid, std::move(r));
    }
  };
  std::fflush(stdout);
  std::fflush(stderr);
  launch();
  progress.update(0, 0, running.size());
  while (!running.empty()) {
    int status = 0;
    const pid_t pid = waitpid(-1, &status, 0);
    if (pid < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error(std::string("waitpid failed: ") + std::strerror(errno));
    }
    auto it = running.find(pid);
    if (it == running.end()) continue;
    Finished f{it->second.job, collect(it->second, status)};
    running.erase(it);
    if (f.run.status != "ok") ++failed;
    store.addRun(f.run);
    f.run.params_json = std::string();  // stored; the summary needs only the metrics
    finished.push_back(std::move(f));
    launch();  // before the update, so that it counts the workers that run from now on
    progress.update(finished.size(), failed, running.size());
  }

  // Summary: per (case, variant), metrics over seeds in seed order.
  std::sort(finished.begin(), finished.end(), [](const Finished& a, const Finished& b) { return a.job.index < b.job.index; });
  std::vector<CaseRuns> case_runs(cases.size());
  for (std::size_t pair = 0; pair < cases.size(); ++pair)
    case_runs[pair] = {cases[pair].case_name, cases[pair].variant, cases[pair].params, {}};
  for (const auto& f : finished) case_runs[f.job.pair].runs.push_back(&f.run);
  case_runs.erase(std::remove_if(case_runs.begin(), case_runs.end(), [](const CaseRuns& c) { return c.runs.empty(); }),
                  case_runs.end());  // not in this shard
  writeSummary(dir, spec.experiment, resolved_spec, context.toJson(), case_runs,
               [&registry](const std::string& name) { return registry.find(name); }, store);

  out << "leash: " << finished.size() << " runs, " << failed << " failed; summary: " << dir << "/summary.json\n";
  if (failed > 0) {
    for (const auto& f : finished)
      if (f.run.status != "ok")
        std::fprintf(stderr, "leash: failed run %s/%s/%lld: %s\n", f.run.case_name.c_str(), f.run.variant.c_str(),
                     static_cast<long long>(f.run.seed), f.run.error.c_str());
  }
  return failed > 0 ? 1 : 0;
}

}  // namespace leash::experiments

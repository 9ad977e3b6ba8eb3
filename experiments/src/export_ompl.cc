#include "leash/experiments/export_ompl.h"

#include <sqlite3.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <vector>

#include "leash/core/error.h"
#include "leash/experiments/json_text.h"
#include "leash/experiments/merge.h"
#include "leash/experiments/runner.h"

namespace fs = std::filesystem;

namespace leash::experiments {
namespace {

/// Columns of `runs` after id, experimentid and plannerid that are not metrics.
const std::vector<std::pair<std::string, std::string>>& fixedRunColumns() {
  static const std::vector<std::pair<std::string, std::string>> columns{
      {"seed", "INTEGER"}, {"solved", "BOOLEAN"}, {"status", "ENUM"}, {"time", "REAL"}};
  return columns;
}

/// The `status` enum (value = index).
const std::vector<std::string>& statusNames() {
  static const std::vector<std::string> names{"success", "collision", "missed the set point", "run failed"};
  return names;
}

/// Progress columns after runid and time.
const std::vector<std::string>& progressColumns() {
  static const std::vector<std::string> columns{"leader_distance_m", "clearance_static_m", "clearance_people_m"};
  return columns;
}

bool isColumnName(const std::string& s) {
  if (s.empty() || s.size() > 128 || !(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_')) return false;
  return std::all_of(s.begin(), s.end(), [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; });
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

/// The database being written; SQLite errors are internal (the file was creatable).
class Writer {
 public:
  explicit Writer(const std::string& path) : path_(path) {
    if (sqlite3_open_v2(path.c_str(), &db_, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr) != SQLITE_OK) {
      const std::string msg = db_ ? sqlite3_errmsg(db_) : "out of memory";
      sqlite3_close(db_);
      db_ = nullptr;
      throw InputError(path + ": cannot create the database: " + msg);
    }
  }
  ~Writer() { sqlite3_close(db_); }
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  void exec(const std::string& sql) {
    char* err = nullptr;
    if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
      const std::string msg = err ? err : sqlite3_errmsg(db_);
      sqlite3_free(err);
      throw std::runtime_error(path_ + ": sqlite: " + msg);
    }
  }
  sqlite3_stmt* prepare(const std::string& sql) {
    sqlite3_stmt* s = nullptr;
    if (sqlite3_prepare_v2(db_, sql.c_str(), -1, &s, nullptr) != SQLITE_OK)
      throw std::runtime_error(path_ + ": sqlite prepare: " + sqlite3_errmsg(db_));
    return s;
  }
  std::int64_t insert(sqlite3_stmt* s) {
    if (sqlite3_step(s) != SQLITE_DONE) throw std::runtime_error(path_ + ": sqlite insert: " + sqlite3_errmsg(db_));
    sqlite3_reset(s);
    sqlite3_clear_bindings(s);
    return sqlite3_last_insert_rowid(db_);
  }

 private:
  sqlite3* db_ = nullptr;
  std::string path_;
};

struct Stmt {
  sqlite3_stmt* s;
  ~Stmt() { sqlite3_finalize(s); }
};

void bindText(sqlite3_stmt* s, int i, const std::string& v) { sqlite3_bind_text(s, i, v.c_str(), -1, SQLITE_TRANSIENT); }
void bindOptional(sqlite3_stmt* s, int i, const std::optional<double>& v) {
  if (v && std::isfinite(*v)) sqlite3_bind_double(s, i, *v);
  else sqlite3_bind_null(s, i);
}

std::optional<double> metric(const StoredRun& r, const std::string& name) {
  const auto it = r.metrics.find(name);
  return it == r.metrics.end() ? std::nullopt : std::optional<double>(it->second);
}

/// One sample of trajectories.csv.
struct Sample {
  double t_s;
  std::optional<double> values[3];  // progressColumns()
};

/// A cell as a number; empty, "nan" and infinities are "no value". Throws InputError for anything else.
std::optional<double> cell(const std::string& text, const std::string& where) {
  if (text.empty()) return std::nullopt;
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size() || errno == ERANGE)
    throw InputError(where + ": \"" + text + "\": expected a number");
  if (!std::isfinite(v)) return std::nullopt;
  return v;
}

/// The progress samples of one run: trajectories.csv in its folder (none if it has no such file).
std::vector<Sample> readTrajectory(const std::string& run_folder) {
  const std::string file = run_folder + "/trajectories.csv";
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) return {};
  const std::uintmax_t size = fs::file_size(file, ec);
  if (ec || size > kMaxTrajectoryBytes)
    throw InputError(file + ": larger than " + std::to_string(kMaxTrajectoryBytes) + " bytes, the limit for a trajectory log");
  std::ifstream in(file, std::ios::binary);
  std::string line;
  if (!std::getline(in, line)) throw InputError(file + ":1: expected a header line");
  auto split = [](const std::string& s) {
    std::vector<std::string> out(1);
    for (char c : s) {
      if (c == ',') out.emplace_back();
      else if (c != '\r') out.back() += c;
    }
    return out;
  };
  const std::vector<std::string> header = split(line);
  auto column = [&](const char* name) -> std::size_t {
    const auto it = std::find(header.begin(), header.end(), name);
    if (it == header.end()) throw InputError(file + ":1: column " + std::string(name) + " missing");
    return static_cast<std::size_t>(it - header.begin());
  };
  const std::size_t t = column("t_s"), rx = column("robot_x_m"), ry = column("robot_y_m"), lx = column("leader_x_m"),
                    ly = column("leader_y_m"), cs = column("clearance_static_m"), cp = column("clearance_people_m");
  std::vector<Sample> out;
  for (std::size_t n = 2; std::getline(in, line); ++n) {
    if (line.empty()) continue;
    const std::vector<std::string> cells = split(line);
    const std::string where = file + ":" + std::to_string(n);
    if (cells.size() != header.size())
      throw InputError(where + ": " + std::to_string(cells.size()) + " cells, the header has " + std::to_string(header.size()));
    const std::optional<double> time = cell(cells[t], where);
    if (!time) throw InputError(where + ": t_s: expected a finite time");
    Sample s{*time, {}};
    const auto x = cell(cells[rx], where), y = cell(cells[ry], where), a = cell(cells[lx], where), b = cell(cells[ly], where);
    if (x && y && a && b) s.values[0] = std::hypot(*a - *x, *b - *y);
    s.values[1] = cell(cells[cs], where);
    s.values[2] = cell(cells[cp], where);
    out.push_back(s);
  }
  return out;
}

std::string quote(const std::string& name) { return "\"" + name + "\""; }

}  // namespace

OmplExportCounts exportOmpl(const std::string& dir, const std::string& out_db) {
  const ResultsFolder folder = readResultsFolder(dir);
  const nlohmann::json& spec = folder.summary["spec"];
  const std::string kind = spec.value("kind", std::string());
  if (kind != "follow")
    throw InputError(dir + ": kind " + (kind.empty() ? "(none)" : kind) +
                     ": --ompl exports a planner comparison, a results folder of kind follow");
  const std::string db_file = (fs::path(dir) / "results.sqlite").string();

  // Metric columns, every metric of the folder, sorted.
  std::set<std::string> names;
  for (const StoredRun& r : folder.runs)
    for (const auto& [name, v] : r.metrics) names.insert(name);
  std::set<std::string> taken{"id", "experimentid", "plannerid"};
  for (const auto& [name, type] : fixedRunColumns()) taken.insert(name);
  for (const std::string& name : names) {
    if (!isColumnName(name))
      throw InputError(db_file + ": metric name \"" + name + "\": not an SQL column name ([A-Za-z_][A-Za-z0-9_]*, at most 128)");
    if (taken.count(lower(name)))
      throw InputError(db_file + ": metric name \"" + name + "\": clashes with OMPL's runs column " + lower(name));
  }

  // The pipeline configuration of every run.
  std::vector<std::string> settings(folder.runs.size());
  for (std::size_t i = 0; i < folder.runs.size(); ++i) {
    const StoredRun& r = folder.runs[i];
    nlohmann::json params;
    try {
      params = nlohmann::json::parse(r.params_json);
    } catch (const nlohmann::json::exception& e) {
      throw InputError(db_file + ": run " + r.case_name + "/" + r.variant + "/" + std::to_string(r.seed) +
                       ": params_json is not valid JSON: " + e.what());
    }
    if (!params.is_object() || !params.contains("pipeline") || !params["pipeline"].is_object())
      throw InputError(db_file + ": run " + r.case_name + "/" + r.variant + "/" + std::to_string(r.seed) +
                       ": its configuration (params_json) has no pipeline section");
    settings[i] = dumpJson(params["pipeline"]);
  }

  // The output: a folder, or a file that is not SQLite, is never replaced.
  std::error_code ec;
  const fs::file_status st = fs::status(out_db, ec);
  if (fs::exists(st)) {
    if (fs::is_directory(st)) throw InputError(out_db + ": is a folder; expected the path of the database file to write");
    std::ifstream probe(out_db, std::ios::binary);
    char magic[16] = {0};
    probe.read(magic, sizeof magic);
    if (probe.gcount() > 0 && std::memcmp(magic, "SQLite format 3", 16) != 0)
      throw InputError(out_db + ": exists and is not an SQLite database; leash replaces only a database");
  }
  const fs::path parent = fs::path(out_db).parent_path();
  if (!parent.empty() && !fs::is_directory(parent, ec))
    throw InputError(out_db + ": cannot create the database: no folder " + parent.string());
  const std::string tmp = out_db + ".tmp";
  fs::remove(tmp, ec);
  OmplExportCounts counts;
  try {
    Writer w(tmp);
    w.exec("PRAGMA foreign_keys = ON;");
    w.exec("BEGIN;");
    // The schema of ompl_benchmark_statistics (OMPL 1.5).
    w.exec("CREATE TABLE experiments (id INTEGER PRIMARY KEY AUTOINCREMENT, name VARCHAR(512), totaltime REAL, "
           "timelimit REAL, memorylimit REAL, runcount INTEGER, version VARCHAR(128), hostname VARCHAR(1024), "
           "cpuinfo TEXT, date DATETIME, seed VARCHAR(24), setup TEXT);");
    w.exec("CREATE TABLE plannerConfigs (id INTEGER PRIMARY KEY AUTOINCREMENT, name VARCHAR(512) NOT NULL, settings TEXT);");
    w.exec("CREATE TABLE enums (name VARCHAR(512), value INTEGER, description TEXT, PRIMARY KEY (name, value));");
    std::string runs_sql =
        "CREATE TABLE runs (id INTEGER PRIMARY KEY AUTOINCREMENT, experimentid INTEGER, plannerid INTEGER";
    for (const auto& [name, type] : fixedRunColumns()) runs_sql += ", " + quote(name) + " " + type;
    for (const std::string& name : names) runs_sql += ", " + quote(name) + " REAL";
    runs_sql += ", FOREIGN KEY (experimentid) REFERENCES experiments(id) ON DELETE CASCADE, "
                "FOREIGN KEY (plannerid) REFERENCES plannerConfigs(id) ON DELETE CASCADE);";
    w.exec(runs_sql);
    std::string progress_sql = "CREATE TABLE progress (runid INTEGER, time REAL";
    for (const std::string& name : progressColumns()) progress_sql += ", " + quote(name) + " REAL";
    w.exec(progress_sql + ", PRIMARY KEY (runid, time), FOREIGN KEY (runid) REFERENCES runs(id) ON DELETE CASCADE);");

    {
      Stmt e{w.prepare("INSERT INTO enums VALUES ('status', ?, ?);")};
      for (std::size_t v = 0; v < statusNames().size(); ++v) {
        sqlite3_bind_int64(e.s, 1, static_cast<std::int64_t>(v));
        bindText(e.s, 2, statusNames()[v]);
        w.insert(e.s);
      }
    }

    const nlohmann::json& ctx = folder.summary["context"];
    auto ctxText = [&](const char* key) { return ctx.contains(key) && ctx[key].is_string() ? ctx[key].get<std::string>() : ""; };
    std::map<std::string, std::int64_t> experiment_id;
    std::map<std::pair<std::string, std::string>, std::int64_t> planner_id;
    Stmt ex{w.prepare("INSERT INTO experiments (name, totaltime, timelimit, memorylimit, runcount, version, hostname, "
                      "cpuinfo, date, seed, setup) VALUES (?, ?, ?, 0, ?, ?, ?, ?, ?, ?, ?);")};
    Stmt pc{w.prepare("INSERT INTO plannerConfigs (name, settings) VALUES (?, ?);")};
    std::string run_sql = "INSERT INTO runs (experimentid, plannerid";
    for (const auto& [name, type] : fixedRunColumns()) run_sql += ", " + quote(name);
    for (const std::string& name : names) run_sql += ", " + quote(name);
    run_sql += ") VALUES (?, ?";
    for (std::size_t i = 0; i < fixedRunColumns().size() + names.size(); ++i) run_sql += ", ?";
    Stmt rn{w.prepare(run_sql + ");")};
    std::string progress_insert = "INSERT OR IGNORE INTO progress (runid, time";
    for (const std::string& name : progressColumns()) progress_insert += ", " + quote(name);
    Stmt pg{w.prepare(progress_insert + ") VALUES (?, ?, ?, ?, ?);")};

    // Experiments: the cases, in summary order.
    std::map<std::string, std::vector<const FolderCase*>> cases_of;
    std::vector<std::string> case_order;
    for (const FolderCase& fc : folder.cases) {
      if (!cases_of.count(fc.case_name)) case_order.push_back(fc.case_name);
      cases_of[fc.case_name].push_back(&fc);
    }
    for (const std::string& name : case_order) {
      double total = 0;
      std::size_t runcount = 0;
      std::optional<double> timelimit;
      std::int64_t first_seed = INT64_MAX;
      for (const FolderCase* fc : cases_of[name]) {
        runcount = std::max(runcount, fc->runs.size());
        for (std::size_t ri : fc->runs) {
          const StoredRun& r = folder.runs[ri];
          total += r.wall_s;
          first_seed = std::min(first_seed, r.seed);
          const nlohmann::json params = nlohmann::json::parse(r.params_json);
          if (!timelimit && params.contains("scene") && params["scene"].is_object() &&
              params["scene"].contains("duration_s") && params["scene"]["duration_s"].is_number())
            timelimit = params["scene"]["duration_s"].get<double>();
        }
      }
      const nlohmann::json setup{{"experiment", folder.summary["experiment"]},
                                 {"case", name},
                                 {"params", cases_of[name].front()->params},
                                 {"git_sha", ctxText("git_sha")},
                                 {"build_type", ctxText("build_type")}};
      bindText(ex.s, 1, name);
      sqlite3_bind_double(ex.s, 2, total);
      bindOptional(ex.s, 3, timelimit);
      sqlite3_bind_int64(ex.s, 4, static_cast<std::int64_t>(runcount));
      bindText(ex.s, 5, "leash " + (ctxText("leash_version").empty() ? std::string("0.0.0") : ctxText("leash_version")));
      bindText(ex.s, 6, ctxText("host"));
      bindText(ex.s, 7, ctxText("cpu"));
      bindText(ex.s, 8, ctxText("started_at"));
      bindText(ex.s, 9, first_seed == INT64_MAX ? std::string() : std::to_string(first_seed));
      bindText(ex.s, 10, dumpJson(setup));
      experiment_id[name] = w.insert(ex.s);
      ++counts.experiments;
    }

    // Runs in summary order (case, variant, seed), their planner configurations and progress.
    for (const FolderCase& fc : folder.cases)
      for (std::size_t ri : fc.runs) {
        const StoredRun& r = folder.runs[ri];
        const auto key = std::make_pair(r.variant, settings[ri]);
        auto it = planner_id.find(key);
        if (it == planner_id.end()) {
          bindText(pc.s, 1, r.variant);
          bindText(pc.s, 2, settings[ri]);
          it = planner_id.emplace(key, w.insert(pc.s)).first;
          ++counts.planner_configs;
        }
        sqlite3_bind_int64(rn.s, 1, experiment_id.at(r.case_name));
        sqlite3_bind_int64(rn.s, 2, it->second);
        sqlite3_bind_int64(rn.s, 3, r.seed);
        const std::optional<double> success = metric(r, "success");
        if (success) sqlite3_bind_int64(rn.s, 4, *success >= 0.5 ? 1 : 0);
        else sqlite3_bind_null(rn.s, 4);
        const double collisions = metric(r, "collisions_static").value_or(0) + metric(r, "collisions_people").value_or(0);
        if (r.status != "ok") sqlite3_bind_int64(rn.s, 5, 3);
        else if (success && *success >= 0.5) sqlite3_bind_int64(rn.s, 5, 0);
        else if (collisions > 0) sqlite3_bind_int64(rn.s, 5, 1);
        else if (success) sqlite3_bind_int64(rn.s, 5, 2);
        else sqlite3_bind_null(rn.s, 5);
        const std::optional<double> planner_ms = metric(r, "runtime_planner_p50_ms");
        bindOptional(rn.s, 6, planner_ms ? std::optional<double>(*planner_ms / 1000) : std::nullopt);
        int i = 7;
        for (const std::string& name : names) bindOptional(rn.s, i++, metric(r, name));
        const std::int64_t run_id = w.insert(rn.s);
        ++counts.runs;
        const std::string run_folder = dir + "/runs/" + safeName(r.case_name) + "/" + safeName(r.variant) + "/" +
                                       std::to_string(r.seed);
        for (const Sample& s : readTrajectory(run_folder)) {
          sqlite3_bind_int64(pg.s, 1, run_id);
          sqlite3_bind_double(pg.s, 2, s.t_s);
          for (int c = 0; c < 3; ++c) bindOptional(pg.s, 3 + c, s.values[c]);
          w.insert(pg.s);
          ++counts.progress_rows;
        }
      }
    w.exec("COMMIT;");
  } catch (...) {
    fs::remove(tmp, ec);
    throw;
  }
  fs::rename(tmp, out_db, ec);
  if (ec) {
    fs::remove(tmp);
    throw InputError(out_db + ": cannot write: " + ec.message());
  }
  return counts;
}

}  // namespace leash::experiments

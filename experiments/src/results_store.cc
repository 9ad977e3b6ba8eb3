#include "leash/experiments/results_store.h"

#include <sqlite3.h>

#include <cstdio>
#include <stdexcept>

namespace leash::experiments {
namespace {

struct Statement {
  sqlite3_stmt* s = nullptr;
  Statement(sqlite3* db, const char* sql) {
    if (sqlite3_prepare_v2(db, sql, -1, &s, nullptr) != SQLITE_OK)
      throw std::runtime_error(std::string("sqlite prepare: ") + sqlite3_errmsg(db));
  }
  ~Statement() { sqlite3_finalize(s); }
  void text(int i, const std::string& v) { sqlite3_bind_text(s, i, v.c_str(), -1, SQLITE_TRANSIENT); }
  void real(int i, double v) { sqlite3_bind_double(s, i, v); }
  void integer(int i, std::int64_t v) { sqlite3_bind_int64(s, i, v); }
  void step(sqlite3* db) {
    if (sqlite3_step(s) != SQLITE_DONE) throw std::runtime_error(std::string("sqlite step: ") + sqlite3_errmsg(db));
    sqlite3_reset(s);
  }
};

}  // namespace

ResultsStore::ResultsStore(const std::string& path) : path_(path) {
  std::remove(path.c_str());
  if (sqlite3_open(path.c_str(), &db_) != SQLITE_OK) {
    const std::string msg = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    db_ = nullptr;
    throw std::runtime_error(path + ": cannot create the results database: " + msg);
  }
  exec("PRAGMA journal_mode=WAL;");
  exec("CREATE TABLE context(key TEXT PRIMARY KEY, value TEXT);");
  exec("CREATE TABLE runs(id INTEGER PRIMARY KEY, \"case\" TEXT NOT NULL, variant TEXT NOT NULL, seed INTEGER NOT NULL,"
       " params_json TEXT, status TEXT NOT NULL, error TEXT, wall_s REAL, cpu_s REAL, started_at TEXT, run_dir TEXT);");
  exec("CREATE TABLE metrics(run_id INTEGER NOT NULL REFERENCES runs(id), name TEXT NOT NULL, value REAL,"
       " PRIMARY KEY (run_id, name));");
  exec("CREATE TABLE metric_info(name TEXT PRIMARY KEY, unit TEXT, better TEXT, aggregation TEXT,"
       " description TEXT, runtime INTEGER);");
}

ResultsStore::~ResultsStore() {
  if (db_) {
    sqlite3_exec(db_, "PRAGMA journal_mode=DELETE;", nullptr, nullptr, nullptr);
    sqlite3_close(db_);
  }
}

void ResultsStore::exec(const std::string& sql) {
  char* err = nullptr;
  if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
    const std::string msg = err ? err : "unknown error";
    sqlite3_free(err);
    throw std::runtime_error(path_ + ": sqlite: " + msg);
  }
}

void ResultsStore::setContext(const std::map<std::string, std::string>& context) {
  exec("BEGIN;");
  Statement st(db_, "INSERT OR REPLACE INTO context(key, value) VALUES (?, ?);");
  for (const auto& [k, v] : context) {
    st.text(1, k);
    st.text(2, v);
    st.step(db_);
  }
  exec("COMMIT;");
}

std::int64_t ResultsStore::addRun(const StoredRun& run) {
  exec("BEGIN;");
  Statement st(db_,
               "INSERT INTO runs(\"case\", variant, seed, params_json, status, error, wall_s, cpu_s, started_at, run_dir)"
               " VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?);");
  st.text(1, run.case_name);
  st.text(2, run.variant);
  st.integer(3, run.seed);
  st.text(4, run.params_json);
  st.text(5, run.status);
  st.text(6, run.error);
  st.real(7, run.wall_s);
  st.real(8, run.cpu_s);
  st.text(9, run.started_at);
  st.text(10, run.run_dir);
  st.step(db_);
  const std::int64_t id = sqlite3_last_insert_rowid(db_);
  Statement m(db_, "INSERT INTO metrics(run_id, name, value) VALUES (?, ?, ?);");
  for (const auto& [name, value] : run.metrics) {
    m.integer(1, id);
    m.text(2, name);
    m.real(3, value);
    m.step(db_);
  }
  exec("COMMIT;");
  return id;
}

void ResultsStore::addMetricInfo(const std::string& name, const std::string& unit, const std::string& better,
                                 const std::string& aggregation, const std::string& description, bool runtime) {
  Statement st(db_, "INSERT OR REPLACE INTO metric_info VALUES (?, ?, ?, ?, ?, ?);");
  st.text(1, name);
  st.text(2, unit);
  st.text(3, better);
  st.text(4, aggregation);
  st.text(5, description);
  st.integer(6, runtime ? 1 : 0);
  st.step(db_);
}

}  // namespace leash::experiments

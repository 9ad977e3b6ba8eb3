// RecordedEpisode: reads and checks an episode folder (EPISODE_FORMAT.md) and replays it step by step.
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

#include "episode_internal.h"
#include "leash/core/error.h"
#include "leash/recorded/episode.h"
#include "leash/recorded/sigmf.h"
#include "quote.h"

namespace leash::recorded {

namespace fs = std::filesystem;
using internal::Json;

namespace {

/// Largest scan / image the reader accepts (points or pixels); guards allocations from corrupt indexes.
constexpr std::int64_t kMaxElements = std::int64_t{1} << 28;

/// What a non-regular file is, for messages ("a folder").
std::string fileKind(fs::file_type type) {
  switch (type) {
    case fs::file_type::directory: return "a folder";
    case fs::file_type::fifo: return "a FIFO";
    case fs::file_type::character:
    case fs::file_type::block: return "a device";
    case fs::file_type::socket: return "a socket";
    default: return "of an unknown type";
  }
}

/// The bytes of the regular file `path` (symbolic links followed). Throws InputError naming `path` if it
/// is missing, unreadable or anything but a regular file: a folder made the stream buffer throw
/// std::ios_base::failure, a FIFO or device blocks or never ends.
std::string readWholeFile(const std::string& path) {
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (ec) throw InputError(path + ": cannot open: " + ec.message());
  if (status.type() != fs::file_type::regular)
    throw InputError(path + ": is " + fileKind(status.type()) + ", expected a regular file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open: " + std::strerror(errno));
  std::string s((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw InputError(path + ": cannot read: " + std::strerror(errno));
  return s;
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t pos = s.find(sep, start);
    out.push_back(s.substr(start, pos == std::string::npos ? std::string::npos : pos - start));
    if (pos == std::string::npos) break;
    start = pos + 1;
  }
  return out;
}

/// Line-by-line access to one text file (CSV or JSONL) with "PATH:LINE: what" errors.
class LineFile {
 public:
  /// Reads `path`; `header` (CSV) must be its first line, nullptr for JSONL.
  LineFile(std::string path, const char* header) : path_(std::move(path)), text_(readWholeFile(path_)) {
    if (!text_.empty() && text_.back() != '\n') {
      std::int64_t lines = 1;
      for (char c : text_) lines += c == '\n';
      fail(lines, "truncated: the last line has no line end");
    }
    if (text_.find('\0') != std::string::npos) {
      std::int64_t line = 1;
      for (std::size_t i = 0; text_[i] != '\0'; ++i) line += text_[i] == '\n';
      fail(line, "unexpected NUL byte");
    }
    if (header) {
      columns_ = split(header, ',');
      if (!next()) throw InputError(path_ + ": empty file; expected the header line '" + std::string(header) + "'");
      if (current_ != header)
        fail(line_, "expected the header '" + std::string(header) + "', got '" + internal::quoteForMessage(current_) +
                        "'");
    }
  }
  /// Advances to the next line; false at the end of the file. For CSV, splits it into cells.
  bool next() {
    if (pos_ >= text_.size()) return false;
    const std::size_t end = text_.find('\n', pos_);
    current_ = text_.substr(pos_, end - pos_);
    pos_ = end + 1;
    ++line_;
    if (!columns_.empty() && line_ > 1) {
      cells_ = split(current_, ',');
      if (cells_.size() != columns_.size())
        fail(line_, "expected " + std::to_string(columns_.size()) + " columns, got " + std::to_string(cells_.size()));
    }
    return true;
  }
  const std::string& text() const { return current_; }
  std::int64_t line() const { return line_; }
  const std::string& path() const { return path_; }
  [[noreturn]] void fail(std::int64_t line, const std::string& what) const {
    throw InputError(path_ + ":" + std::to_string(line) + ": " + what);
  }
  [[noreturn]] void fail(const std::string& what) const { fail(line_, what); }

  std::int64_t i64(std::size_t col) const {
    const std::string& s = cell(col);
    errno = 0;
    char* end = nullptr;
    const long long v = std::strtoll(s.c_str(), &end, 10);
    if (s.empty() || *end != '\0' || errno == ERANGE || std::isspace(static_cast<unsigned char>(s[0])))
      fail("column '" + columns_[col] + "': expected an integer, got '" + internal::quoteForMessage(s) + "'");
    return v;
  }
  int i32(std::size_t col) const {
    const std::int64_t v = i64(col);
    if (v < INT32_MIN || v > INT32_MAX) fail("column '" + columns_[col] + "': integer out of range: " + cell(col));
    return static_cast<int>(v);
  }
  double f64(std::size_t col) const {
    const std::string& s = cell(col);
    char* end = nullptr;
    const double v = std::strtod(s.c_str(), &end);
    if (s.empty() || *end != '\0' || std::isspace(static_cast<unsigned char>(s[0])))
      fail("column '" + columns_[col] + "': expected a number, got '" + internal::quoteForMessage(s) + "'");
    return v;
  }
  bool flag(std::size_t col) const {
    const std::string& s = cell(col);
    if (s != "0" && s != "1")
      fail("column '" + columns_[col] + "': expected 0 or 1, got '" + internal::quoteForMessage(s) + "'");
    return s == "1";
  }
  const std::string& cell(std::size_t col) const { return cells_[col]; }

 private:
  std::string path_;
  std::string text_;
  std::size_t pos_ = 0;
  std::int64_t line_ = 0;
  std::string current_;
  std::vector<std::string> columns_;
  std::vector<std::string> cells_;
};

enum Kind { kOdo = 0, kLidar = 1, kDepth = 2, kDet = 3, kAoa = 4, kKinds = 5 };
const char* const kKindNames[kKinds] = {"odometry", "lidar", "depth", "detections", "aoa"};

struct LidarRef {
  TimeNs t_ns = 0;
  int num_rings = 0;
  int azimuth_steps = 0;
  std::string path;
};
struct DepthRef {
  TimeNs t_ns = 0;
  int camera = 0;
  int width = 0;
  int height = 0;
  std::int64_t offset = 0;
};
struct AoaRef {
  TimeNs t_ns = 0;
  double sample_rate_hz = 0;
  double center_frequency_hz = 0;
  std::size_t sigmf_cycle = 0;
};
struct StepRow {
  TimeNs t_ns = 0;
  VelocityCommand command;
  std::int64_t count[kKinds] = {};
  std::int64_t first[kKinds] = {};  // index of the step's first message of each kind
  std::int64_t people = 0;
  std::int64_t first_person = 0;
};

/// Maps message row r of a kind to the step the counts of steps.csv put it in.
class StepCursor {
 public:
  StepCursor(const std::vector<StepRow>& steps, Kind kind) : steps_(steps), kind_(kind) {}
  /// The step of the next row, or -1 if steps.csv announces no more rows.
  std::int64_t next() {
    while (step_ < static_cast<std::int64_t>(steps_.size()) &&
           used_ >= steps_[static_cast<std::size_t>(step_)].count[kind_]) {
      ++step_;
      used_ = 0;
    }
    if (step_ >= static_cast<std::int64_t>(steps_.size())) return -1;
    ++used_;
    return step_;
  }

 private:
  const std::vector<StepRow>& steps_;
  Kind kind_;
  std::int64_t step_ = 0;
  std::int64_t used_ = 0;
};

}  // namespace

struct RecordedEpisode::Impl {
  std::string dir;
  fs::path root;
  EpisodeInfo info;
  SensorSuite suite;
  bool has_truth = false;
  Pose2 X_WO;  // the odometry frame in the world (truth_X_WO; identity in format 1)
  std::int64_t num_steps = 0;
  std::int64_t next_step = 0;
  std::vector<StepRow> steps;
  std::vector<Odometry> odometry;
  std::vector<LidarRef> lidar;
  std::vector<DepthRef> depth;
  std::vector<DetectionFrame> detections;
  std::vector<AoaRef> aoa;
  std::vector<GroundTruth> truth;  // people empty; filled from `people` on replay
  std::vector<PersonTruth> people;
  std::unique_ptr<SigmfAoaReader> sigmf;
  std::vector<std::string> depth_paths;
  std::vector<std::unique_ptr<std::ifstream>> depth_files;
  // Storage reused from step to step (a VLP-16 scan is 0.8 MB; fresh allocations page-fault).
  std::vector<unsigned char> points_buffer;  // one scan's PCD point records
  std::vector<LidarScan> spare_scans;
  std::vector<DepthImage> spare_images;

  std::string path(const std::string& rel) const { return (root / rel).string(); }
  void load();
  void loadSteps(std::int64_t totals[kKinds]);
  void loadOdometry(std::int64_t total);
  void loadLidar(std::int64_t total);
  void loadDepth(std::int64_t total);
  void loadDetections(std::int64_t total);
  void loadAoa(std::int64_t total);
  void loadTruth(std::int64_t people_total);
  void readScan(const LidarRef& ref, LidarScan& scan);
  void readDepth(const DepthRef& ref, DepthImage& image);
};

namespace {

/// Checks that a message file ended exactly where steps.csv says (`next` of its cursor is -1).
void expectEnd(const LineFile& f, StepCursor& cursor, std::int64_t rows, std::int64_t total) {
  if (cursor.next() != -1)
    throw InputError(f.path() + ": " + std::to_string(rows) + " rows, steps.csv announces " + std::to_string(total));
}

/// The step of the next row of `f` from `cursor`, checked against the row's own step column `col`.
std::int64_t checkedStep(const LineFile& f, StepCursor& cursor, std::int64_t total, std::size_t col) {
  const std::int64_t expected = cursor.next();
  if (expected < 0) f.fail("more rows than steps.csv announces (" + std::to_string(total) + ")");
  const std::int64_t step = f.i64(col);
  if (step != expected)
    f.fail("step " + std::to_string(step) + ", but steps.csv puts this row in step " + std::to_string(expected));
  return step;
}

}  // namespace

void RecordedEpisode::Impl::loadSteps(std::int64_t totals[kKinds]) {
  LineFile f(path(internal::kStepsCsv), internal::kStepsHeader);
  std::int64_t sums[kKinds] = {};
  std::int64_t k = 0;
  while (f.next()) {
    if (k >= num_steps) f.fail("more steps than episode.json's num_steps (" + std::to_string(num_steps) + ")");
    StepRow row;
    const std::int64_t step = f.i64(0);
    if (step != k) f.fail("step " + std::to_string(step) + ", expected " + std::to_string(k));
    row.t_ns = f.i64(1);
    const TimeNs expected = info.start_ns + (k + 1) * info.step_ns;
    if (row.t_ns != expected)
      f.fail("t_ns " + std::to_string(row.t_ns) + ", expected start_ns + (step + 1) * step_ns = " +
             std::to_string(expected));
    row.command.vx_mps = f.f64(2);
    row.command.vy_mps = f.f64(3);
    row.command.yaw_rate_radps = f.f64(4);
    for (int i = 0; i < kKinds; ++i) {
      row.count[i] = f.i64(static_cast<std::size_t>(5 + i));
      if (row.count[i] < 0 || row.count[i] > kMaxElements)
        f.fail(std::string("column '") + kKindNames[i] + "': expected a count >= 0, got " + std::to_string(row.count[i]));
      row.first[i] = sums[i];
      sums[i] += row.count[i];
    }
    steps.push_back(row);
    ++k;
  }
  if (k != num_steps)
    throw InputError(f.path() + ": " + std::to_string(k) + " steps, episode.json says " + std::to_string(num_steps));
  for (int i = 0; i < kKinds; ++i)
    if (sums[i] != totals[i])
      throw InputError(f.path() + ": the steps' " + kKindNames[i] + " counts sum to " + std::to_string(sums[i]) +
                       ", episode.json says " + std::to_string(totals[i]));
}

void RecordedEpisode::Impl::loadOdometry(std::int64_t total) {
  LineFile f(path(internal::kOdometryCsv), internal::kOdometryHeader);
  StepCursor cursor(steps, kOdo);
  while (f.next()) {
    checkedStep(f, cursor, total, 0);
    Odometry o;
    o.t_ns = f.i64(1);
    o.X_OR.x = f.f64(2);
    o.X_OR.y = f.f64(3);
    o.X_OR.yaw = f.f64(4);
    o.vx_mps = f.f64(5);
    o.vy_mps = f.f64(6);
    o.yaw_rate_radps = f.f64(7);
    odometry.push_back(o);
  }
  expectEnd(f, cursor, static_cast<std::int64_t>(odometry.size()), total);
}

void RecordedEpisode::Impl::loadLidar(std::int64_t total) {
  LineFile f(path(internal::kLidarCsv), internal::kLidarHeader);
  StepCursor cursor(steps, kLidar);
  while (f.next()) {
    const auto index = static_cast<std::int64_t>(lidar.size());
    checkedStep(f, cursor, total, 1);
    if (f.i64(0) != index) f.fail("scan " + f.cell(0) + ", expected " + std::to_string(index));
    LidarRef ref;
    ref.t_ns = f.i64(2);
    ref.num_rings = f.i32(3);
    ref.azimuth_steps = f.i32(4);
    if (ref.num_rings <= 0 || ref.azimuth_steps <= 0 ||
        static_cast<std::int64_t>(ref.num_rings) * ref.azimuth_steps > kMaxElements)
      f.fail("num_rings " + std::to_string(ref.num_rings) + " x azimuth_steps " + std::to_string(ref.azimuth_steps) +
             " is not a valid scan size");
    const std::string expected = internal::pcdName(index);
    if (f.cell(5) != expected)
      f.fail("file '" + internal::quoteForMessage(f.cell(5)) + "', expected '" + expected + "'");
    ref.path = path(expected);
    std::error_code ec;
    const std::uintmax_t size = fs::file_size(ref.path, ec);
    if (ec) throw InputError(ref.path + ": cannot open: " + ec.message());
    const std::uintmax_t needed = internal::pcdHeader(ref.num_rings, ref.azimuth_steps).size() +
                                  static_cast<std::uintmax_t>(ref.num_rings) * static_cast<std::uintmax_t>(ref.azimuth_steps) *
                                      internal::kPcdPointBytes;
    // PCL's writer sizes the file in whole memory pages, so zero padding may follow the points.
    if (size < needed)
      throw InputError(ref.path + ": " + std::to_string(size) + " bytes, a " + std::to_string(ref.num_rings) + " x " +
                       std::to_string(ref.azimuth_steps) + " scan needs at least " + std::to_string(needed) +
                       " (truncated)");
    lidar.push_back(std::move(ref));
  }
  expectEnd(f, cursor, static_cast<std::int64_t>(lidar.size()), total);
}

void RecordedEpisode::Impl::loadDepth(std::int64_t total) {
  LineFile f(path(internal::kDepthCsv), internal::kDepthHeader);
  StepCursor cursor(steps, kDepth);
  std::vector<std::int64_t> offsets(suite.cameras.size(), 0);
  while (f.next()) {
    checkedStep(f, cursor, total, 0);
    DepthRef ref;
    ref.t_ns = f.i64(1);
    ref.camera = f.i32(2);
    if (ref.camera < 0 || ref.camera >= static_cast<int>(suite.cameras.size()))
      f.fail("camera " + std::to_string(ref.camera) + ", but episode.json lists " +
             std::to_string(suite.cameras.size()) + " cameras");
    ref.width = f.i32(3);
    ref.height = f.i32(4);
    if (ref.width < 0 || ref.height < 0 || static_cast<std::int64_t>(ref.width) * ref.height > kMaxElements)
      f.fail(std::to_string(ref.width) + " x " + std::to_string(ref.height) + " is not a valid image size");
    ref.offset = f.i64(5);
    auto& next = offsets[static_cast<std::size_t>(ref.camera)];
    if (ref.offset != next)
      f.fail("offset_bytes " + std::to_string(ref.offset) + ", expected " + std::to_string(next) +
             " (the images of a camera are stored back to back)");
    next += static_cast<std::int64_t>(ref.width) * ref.height * 4;
    depth.push_back(ref);
  }
  expectEnd(f, cursor, static_cast<std::int64_t>(depth.size()), total);
  for (std::size_t c = 0; c < suite.cameras.size(); ++c) {
    const std::string p = path(internal::depthName(static_cast<int>(c)));
    std::error_code ec;
    const std::uintmax_t size = fs::file_size(p, ec);
    if (ec) throw InputError(p + ": cannot open: " + ec.message());
    if (size != static_cast<std::uintmax_t>(offsets[c]))
      throw InputError(p + ": " + std::to_string(size) + " bytes, depth.csv's images of camera " + std::to_string(c) +
                       " need " + std::to_string(offsets[c]));
    depth_paths.push_back(p);
    depth_files.push_back(nullptr);
  }
}

void RecordedEpisode::Impl::loadDetections(std::int64_t total) {
  LineFile f(path(internal::kDetectionsJsonl), nullptr);
  StepCursor cursor(steps, kDet);
  while (f.next()) {
    const std::string where = f.path() + ":" + std::to_string(f.line());
    Json j;
    try {
      j = Json::parse(f.text());
    } catch (const Json::exception& e) {
      f.fail(std::string("invalid JSON: ") + e.what());
    }
    const internal::JsonFields jf(where);
    jf.object(j, "");
    const std::int64_t expected = cursor.next();
    if (expected < 0) f.fail("more lines than steps.csv announces (" + std::to_string(total) + ")");
    const std::int64_t step = jf.integer(jf.member(j, "", "step"), "step");
    if (step != expected)
      f.fail("step " + std::to_string(step) + ", but steps.csv puts this line in step " + std::to_string(expected));
    DetectionFrame d;
    d.t_ns = jf.integer(jf.member(j, "", "t_ns"), "t_ns");
    const std::int64_t camera = jf.integer(jf.member(j, "", "camera"), "camera");
    if (camera < 0 || camera >= static_cast<std::int64_t>(suite.cameras.size()))
      f.fail("camera " + std::to_string(camera) + ", but episode.json lists " + std::to_string(suite.cameras.size()) +
             " cameras");
    d.camera = static_cast<int>(camera);
    const Json& boxes = jf.array(jf.member(j, "", "detections"), "detections");
    for (std::size_t i = 0; i < boxes.size(); ++i) {
      const std::string c = "detections[" + std::to_string(i) + "]";
      const Json& b = jf.object(boxes[i], c);
      auto num = [&](const char* key) {
        return static_cast<float>(jf.number(jf.member(b, c, key), c + "." + key));
      };
      auto int32 = [&](const char* key) {
        const std::int64_t v = jf.integer(jf.member(b, c, key), c + "." + key);
        if (v < INT32_MIN || v > INT32_MAX) jf.fail(c + "." + key, "integer out of range: " + std::to_string(v));
        return static_cast<int>(v);
      };
      Detection2D box;
      box.u_min = num("u_min");
      box.v_min = num("v_min");
      box.u_max = num("u_max");
      box.v_max = num("v_max");
      box.score = num("score");
      box.class_id = int32("class_id");
      box.truth_id = int32("truth_id");
      d.detections.push_back(box);
    }
    detections.push_back(std::move(d));
  }
  expectEnd(f, cursor, static_cast<std::int64_t>(detections.size()), total);
}

void RecordedEpisode::Impl::loadAoa(std::int64_t total) {
  LineFile f(path(internal::kAoaCsv), internal::kAoaHeader);
  StepCursor cursor(steps, kAoa);
  std::map<std::int64_t, std::size_t> cycle_at;
  if (suite.has_aoa) {
    sigmf = std::make_unique<SigmfAoaReader>(path("aoa.sigmf-meta"));
    const auto& cycles = sigmf->cycles();
    for (std::size_t k = 0; k < cycles.size(); ++k) cycle_at[cycles[k].first_sample] = k;
    if (sigmf->info().sample_rate_hz != suite.aoa.sample_rate_hz)
      throw InputError(sigmf->metaPath() + ": core:sample_rate differs from episode.json's sensors.aoa.sample_rate_hz");
    if (sigmf->info().schedule.cycleSamples() != suite.aoa.schedule.cycleSamples())
      throw InputError(sigmf->metaPath() + ": the cycle length differs from episode.json's sensors.aoa.schedule");
  }
  while (f.next()) {
    checkedStep(f, cursor, total, 1);
    const auto index = static_cast<std::int64_t>(aoa.size());
    if (f.i64(0) != index) f.fail("cycle " + f.cell(0) + ", expected " + std::to_string(index));
    if (!sigmf) f.fail("an AoA cycle, but episode.json's sensors.has_aoa is false");
    AoaRef ref;
    ref.t_ns = f.i64(2);
    ref.sample_rate_hz = f.f64(3);
    ref.center_frequency_hz = f.f64(4);
    const std::int64_t first = f.i64(5);
    const auto it = cycle_at.find(first);
    if (it == cycle_at.end())
      f.fail("no full cycle starts at sample " + std::to_string(first) + " of " + sigmf->dataPath());
    ref.sigmf_cycle = it->second;
    if (ref.sample_rate_hz != sigmf->info().sample_rate_hz)
      f.fail("sample_rate_hz differs from the SigMF core:sample_rate of " + sigmf->metaPath());
    const int capture = sigmf->cycles()[it->second].capture;
    if (ref.center_frequency_hz != sigmf->info().captures[static_cast<std::size_t>(capture)].frequency_hz)
      f.fail("center_frequency_hz differs from the core:frequency of its capture in " + sigmf->metaPath());
    aoa.push_back(ref);
  }
  expectEnd(f, cursor, static_cast<std::int64_t>(aoa.size()), total);
}

void RecordedEpisode::Impl::loadTruth(std::int64_t people_total) {
  LineFile f(path(internal::kTruthCsv), internal::kTruthHeader);
  std::int64_t k = 0;
  std::int64_t people_sum = 0;
  while (f.next()) {
    if (k >= num_steps) f.fail("more rows than episode.json's num_steps (" + std::to_string(num_steps) + ")");
    if (f.i64(0) != k) f.fail("step " + f.cell(0) + ", expected " + std::to_string(k));
    GroundTruth g;
    g.t_ns = f.i64(1);
    g.X_WR.x = f.f64(2);
    g.X_WR.y = f.f64(3);
    g.X_WR.yaw = f.f64(4);
    g.v_R.vx_mps = f.f64(5);
    g.v_R.vy_mps = f.f64(6);
    g.v_R.yaw_rate_radps = f.f64(7);
    g.leader_id = f.i32(8);
    g.p_W_beacon = {f.f64(9), f.f64(10), f.f64(11)};
    g.clearance_static_m = f.f64(12);
    g.clearance_people_m = f.f64(13);
    g.collision_static = f.flag(14);
    g.collision_people = f.flag(15);
    const std::int64_t n = f.i64(16);
    if (n < 0 || n > kMaxElements) f.fail("column 'people': expected a count >= 0, got " + std::to_string(n));
    StepRow& row = steps[static_cast<std::size_t>(k)];
    row.people = n;
    row.first_person = people_sum;
    people_sum += n;
    truth.push_back(std::move(g));
    ++k;
  }
  if (k != num_steps)
    throw InputError(f.path() + ": " + std::to_string(k) + " rows, episode.json says " + std::to_string(num_steps) +
                     " steps");
  if (people_sum != people_total)
    throw InputError(f.path() + ": the steps' people counts sum to " + std::to_string(people_sum) +
                     ", episode.json says " + std::to_string(people_total));

  LineFile p(path(internal::kTruthPeopleCsv), internal::kTruthPeopleHeader);
  std::int64_t step = 0;
  std::int64_t used = 0;
  while (p.next()) {
    while (step < num_steps && used >= steps[static_cast<std::size_t>(step)].people) {
      ++step;
      used = 0;
    }
    if (step >= num_steps) p.fail("more rows than truth.csv announces (" + std::to_string(people_total) + ")");
    ++used;
    if (p.i64(0) != step)
      p.fail("step " + p.cell(0) + ", but truth.csv puts this row in step " + std::to_string(step));
    PersonTruth t;
    t.id = p.i32(1);
    t.p_W = {p.f64(2), p.f64(3)};
    t.v_W = {p.f64(4), p.f64(5)};
    t.radius_m = p.f64(6);
    t.height_m = p.f64(7);
    t.is_leader = p.flag(8);
    people.push_back(t);
  }
  if (static_cast<std::int64_t>(people.size()) != people_total)
    throw InputError(p.path() + ": " + std::to_string(people.size()) + " rows, truth.csv announces " +
                     std::to_string(people_total));
}

void RecordedEpisode::Impl::load() {
  std::error_code ec;
  if (!fs::is_directory(root, ec)) throw InputError(dir + ": not an episode folder (no such folder)");
  const std::string meta_path = path(internal::kEpisodeJson);
  if (!fs::exists(root / internal::kEpisodeJson, ec))
    throw InputError(dir + ": not a complete episode: episode.json is missing (the writer did not finish)");
  Json j;
  try {
    j = Json::parse(readWholeFile(meta_path));
  } catch (const Json::exception& e) {
    throw InputError(meta_path + ": invalid JSON: " + e.what());
  }
  const internal::JsonFields f(meta_path);
  f.object(j, "");
  const std::string format = f.string(f.member(j, "", "format"), "format");
  if (format != internal::kEpisodeFormatName)
    f.fail("format", "expected \"" + std::string(internal::kEpisodeFormatName) + "\", got \"" + format + "\"");
  const std::int64_t version = f.integer(f.member(j, "", "format_version"), "format_version");
  if (version < kOldestEpisodeFormatVersion || version > kEpisodeFormatVersion)
    f.fail("format_version", "version " + std::to_string(version) + " is not supported (this leash reads " +
                                 std::to_string(kOldestEpisodeFormatVersion) + " to " +
                                 std::to_string(kEpisodeFormatVersion) + ")");
  info = internal::infoFromJson(f.member(j, "", "info"), f);
  suite = internal::suiteFromJson(f.member(j, "", "sensors"), f, version);
  num_steps = f.integer(f.member(j, "", "num_steps"), "num_steps");
  if (num_steps < 0) f.fail("num_steps", "expected an integer >= 0, got " + std::to_string(num_steps));
  // Every step time start_ns + (k + 1) * step_ns, k < num_steps, must be an int64: checked once here
  // (step_ns > 0, so the last step's is the extreme).
  TimeNs span_ns = 0, end_ns = 0;
  if (__builtin_mul_overflow(num_steps, info.step_ns, &span_ns) ||
      __builtin_add_overflow(info.start_ns, span_ns, &end_ns))
    f.fail("info.start_ns", "start_ns " + std::to_string(info.start_ns) + " + num_steps " + std::to_string(num_steps) +
                                " x step_ns " + std::to_string(info.step_ns) +
                                " is beyond the int64 nanosecond clock");
  has_truth = f.boolean(f.member(j, "", "has_ground_truth"), "has_ground_truth");
  if (has_truth && version >= 2) X_WO = internal::pose2FromJson(f.member(j, "", "truth_X_WO"), f, "truth_X_WO");
  const Json& counts = f.object(f.member(j, "", "counts"), "counts");
  std::int64_t totals[kKinds];
  for (int i = 0; i < kKinds; ++i) {
    totals[i] = f.integer(f.member(counts, "counts", kKindNames[i]), std::string("counts.") + kKindNames[i]);
    if (totals[i] < 0) f.fail(std::string("counts.") + kKindNames[i], "expected an integer >= 0");
  }
  const std::int64_t people_total = f.integer(f.member(counts, "counts", "truth_people"), "counts.truth_people");

  // Sizes first: a truncated or extended file is named before anything parses it.
  const Json& files = f.object(f.member(j, "", "files"), "files");
  for (auto it = files.begin(); it != files.end(); ++it) {
    const fs::path rel(it.key());
    bool inside = !rel.empty() && rel.is_relative();
    for (const auto& part : rel) inside = inside && part != "..";
    if (!inside) f.fail("files", "'" + it.key() + "' is not a relative path inside the episode");
    const std::uint64_t expected = f.unsignedInteger(it.value(), "files." + it.key());
    const std::string p = path(it.key());
    const std::uintmax_t size = fs::file_size(p, ec);
    if (ec) throw InputError(p + ": missing (episode.json lists it): " + ec.message());
    if (size != expected)
      throw InputError(p + ": truncated or changed: " + std::to_string(size) + " bytes, episode.json says " +
                       std::to_string(expected));
  }

  loadSteps(totals);
  loadOdometry(totals[kOdo]);
  loadLidar(totals[kLidar]);
  loadDepth(totals[kDepth]);
  loadDetections(totals[kDet]);
  loadAoa(totals[kAoa]);
  if (has_truth) loadTruth(people_total);
}

void RecordedEpisode::Impl::readScan(const LidarRef& ref, LidarScan& scan) {
  // The header must be exactly the writer's; the point records that follow it are then read here, not
  // by PCL: PCL's header parser reads one line past "DATA binary", so point data starting with the
  // bytes "DATA" (a first x of 13.27 m) made it throw or re-parse the data as header.
  const std::string header = internal::pcdHeader(ref.num_rings, ref.azimuth_steps);
  const std::size_t n = static_cast<std::size_t>(ref.num_rings) * static_cast<std::size_t>(ref.azimuth_steps);
  std::ifstream file(ref.path, std::ios::binary);
  if (!file) throw InputError(ref.path + ": cannot open: " + std::strerror(errno));
  std::string got(header.size(), '\0');
  file.read(got.data(), static_cast<std::streamsize>(got.size()));
  if (static_cast<std::size_t>(file.gcount()) != got.size() || got != header)
    throw InputError(ref.path + ": not the PCD header lidar.csv implies (binary x y z range azimuth ring valid "
                                "hit_id, WIDTH " +
                     std::to_string(ref.num_rings) + ", HEIGHT " + std::to_string(ref.azimuth_steps) + ")");
  points_buffer.resize(n * internal::kPcdPointBytes);
  file.read(reinterpret_cast<char*>(points_buffer.data()), static_cast<std::streamsize>(points_buffer.size()));
  if (static_cast<std::size_t>(file.gcount()) != points_buffer.size())
    throw InputError(ref.path + ": " + std::to_string(file.gcount()) + " bytes of points after the header, a " +
                     std::to_string(ref.num_rings) + " x " + std::to_string(ref.azimuth_steps) + " scan needs " +
                     std::to_string(points_buffer.size()) + " (the file was truncated after the episode was opened)");
  scan.t_ns = ref.t_ns;
  scan.num_rings = ref.num_rings;
  scan.azimuth_steps = ref.azimuth_steps;
  scan.points.resize(n);
  const unsigned char* in = points_buffer.data();
  for (std::size_t i = 0; i < n; ++i, in += internal::kPcdPointBytes) {
    LidarPoint& p = scan.points[i];
    std::memcpy(&p.x, in + 0, 4);
    std::memcpy(&p.y, in + 4, 4);
    std::memcpy(&p.z, in + 8, 4);
    std::memcpy(&p.range_m, in + 12, 4);
    std::memcpy(&p.azimuth_rad, in + 16, 4);
    std::memcpy(&p.ring, in + 20, 2);
    if (in[22] > 1)
      throw InputError(ref.path + ": point " + std::to_string(i) + ": valid is " + std::to_string(in[22]) +
                       ", expected 0 or 1");
    p.valid = in[22] == 1;
    std::memcpy(&p.hit_id, in + 23, 4);
  }
}

void RecordedEpisode::Impl::readDepth(const DepthRef& ref, DepthImage& image) {
  const auto c = static_cast<std::size_t>(ref.camera);
  if (!depth_files[c]) {
    depth_files[c] = std::make_unique<std::ifstream>(depth_paths[c], std::ios::binary);
    if (!*depth_files[c]) throw InputError(depth_paths[c] + ": cannot open: " + std::strerror(errno));
  }
  std::ifstream& in = *depth_files[c];
  image.t_ns = ref.t_ns;
  image.width = ref.width;
  image.height = ref.height;
  image.depth_m.resize(static_cast<std::size_t>(ref.width) * static_cast<std::size_t>(ref.height));
  const auto bytes = static_cast<std::streamsize>(image.depth_m.size() * sizeof(float));
  in.clear();
  in.seekg(ref.offset);
  in.read(reinterpret_cast<char*>(image.depth_m.data()), bytes);
  if (!in || in.gcount() != bytes)
    throw InputError(depth_paths[c] + ": cannot read " + std::to_string(bytes) + " bytes at offset " +
                     std::to_string(ref.offset) + " (the file was truncated after the episode was opened)");
}

RecordedEpisode::RecordedEpisode(const std::string& dir) : impl_(std::make_unique<Impl>()) {
  impl_->dir = dir;
  impl_->root = fs::path(dir);
  impl_->load();
}

RecordedEpisode::~RecordedEpisode() = default;

const SensorSuite& RecordedEpisode::sensors() const { return impl_->suite; }
TimeNs RecordedEpisode::stepNs() const { return impl_->info.step_ns; }
TimeNs RecordedEpisode::now() const { return impl_->info.start_ns + impl_->next_step * impl_->info.step_ns; }
bool RecordedEpisode::done() const { return impl_->next_step >= impl_->num_steps; }
bool RecordedEpisode::hasGroundTruth() const { return impl_->has_truth; }
const EpisodeInfo& RecordedEpisode::info() const { return impl_->info; }
std::int64_t RecordedEpisode::numSteps() const { return impl_->num_steps; }
std::int64_t RecordedEpisode::stepIndex() const { return impl_->next_step; }
void RecordedEpisode::rewind() { impl_->next_step = 0; }
const std::string& RecordedEpisode::dir() const { return impl_->dir; }

const VelocityCommand& RecordedEpisode::recordedCommand(std::int64_t step) const {
  if (step < 0 || step >= impl_->num_steps)
    throw std::out_of_range("RecordedEpisode::recordedCommand: step " + std::to_string(step) + " is not in [0, " +
                            std::to_string(impl_->num_steps) + ")");
  return impl_->steps[static_cast<std::size_t>(step)].command;
}

void RecordedEpisode::step(const VelocityCommand& /*command: ignored, open loop*/, SensorFrame& frame,
                           GroundTruth* truth) {
  Impl& m = *impl_;
  if (done()) throw std::logic_error("RecordedEpisode::step: the episode " + m.dir + " is exhausted");
  const StepRow& row = m.steps[static_cast<std::size_t>(m.next_step)];
  for (LidarScan& s : frame.lidar) m.spare_scans.push_back(std::move(s));
  for (CameraDepthFrame& d : frame.depth) m.spare_images.push_back(std::move(d.image));
  frame.clear();
  frame.t_ns = row.t_ns;
  auto range = [&](Kind kind) {
    return std::pair<std::size_t, std::size_t>(static_cast<std::size_t>(row.first[kind]),
                                               static_cast<std::size_t>(row.first[kind] + row.count[kind]));
  };
  {
    const auto [b, e] = range(kOdo);
    frame.odometry.assign(m.odometry.begin() + static_cast<std::ptrdiff_t>(b),
                          m.odometry.begin() + static_cast<std::ptrdiff_t>(e));
  }
  {
    const auto [b, e] = range(kLidar);
    for (std::size_t i = b; i < e; ++i) {
      LidarScan scan;
      if (!m.spare_scans.empty()) {
        scan = std::move(m.spare_scans.back());
        m.spare_scans.pop_back();
      }
      m.readScan(m.lidar[i], scan);
      frame.lidar.push_back(std::move(scan));
    }
  }
  {
    const auto [b, e] = range(kDepth);
    for (std::size_t i = b; i < e; ++i) {
      CameraDepthFrame d;
      if (!m.spare_images.empty()) {
        d.image = std::move(m.spare_images.back());
        m.spare_images.pop_back();
      }
      d.camera = m.depth[i].camera;
      m.readDepth(m.depth[i], d.image);
      frame.depth.push_back(std::move(d));
    }
  }
  {
    const auto [b, e] = range(kDet);
    frame.detections.assign(m.detections.begin() + static_cast<std::ptrdiff_t>(b),
                            m.detections.begin() + static_cast<std::ptrdiff_t>(e));
  }
  {
    const auto [b, e] = range(kAoa);
    frame.aoa.resize(e - b);
    for (std::size_t i = b; i < e; ++i) {
      AoaCycle& c = frame.aoa[i - b];
      m.sigmf->readCycle(m.aoa[i].sigmf_cycle, c);
      c.t_ns = m.aoa[i].t_ns;
      c.sample_rate_hz = m.aoa[i].sample_rate_hz;
      c.center_frequency_hz = m.aoa[i].center_frequency_hz;
    }
  }
  if (truth && m.has_truth) {
    *truth = m.truth[static_cast<std::size_t>(m.next_step)];
    truth->X_WO = m.X_WO;
    truth->people.assign(m.people.begin() + static_cast<std::ptrdiff_t>(row.first_person),
                         m.people.begin() + static_cast<std::ptrdiff_t>(row.first_person + row.people));
  }
  ++m.next_step;
}

}  // namespace leash::recorded

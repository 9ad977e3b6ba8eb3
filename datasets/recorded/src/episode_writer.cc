// EpisodeWriter: one episode folder (EPISODE_FORMAT.md), CSV / JSONL / PCD / raw float32 / SigMF.
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

#include <pcl/PCLPointCloud2.h>
#include <pcl/PCLPointField.h>
#include <pcl/io/pcd_io.h>

#include "episode_internal.h"
#include "leash/core/error.h"
#include "leash/recorded/episode.h"
#include "leash/recorded/sigmf.h"

namespace leash::recorded {

namespace fs = std::filesystem;
using internal::appendDouble;
using internal::appendFloat;
using internal::appendInt;
using internal::Json;

namespace {

/// One output text file, appended line by line.
class TextFile {
 public:
  TextFile() = default;
  TextFile(const TextFile&) = delete;
  TextFile& operator=(const TextFile&) = delete;
  ~TextFile() {
    if (f_) std::fclose(f_);
  }
  void open(const std::string& path, const char* header) {
    path_ = path;
    f_ = std::fopen(path.c_str(), "wb");
    if (!f_) throw InputError(path + ": cannot create file: " + std::strerror(errno));
    if (header) {
      std::string line = header;
      line += '\n';
      write(line);
    }
  }
  void write(const std::string& s) {
    if (std::fwrite(s.data(), 1, s.size(), f_) != s.size())
      throw InputError(path_ + ": cannot write: " + std::strerror(errno));
  }
  void writeRaw(const void* data, std::size_t bytes) {
    if (bytes && std::fwrite(data, 1, bytes, f_) != bytes)
      throw InputError(path_ + ": cannot write: " + std::strerror(errno));
  }
  void close() {
    if (!f_) return;
    const bool ok = std::fflush(f_) == 0;
    const bool closed = std::fclose(f_) == 0;
    f_ = nullptr;
    if (!ok || !closed) throw InputError(path_ + ": cannot write: " + std::strerror(errno));
  }
  bool isOpen() const { return f_ != nullptr; }

 private:
  std::string path_;
  std::FILE* f_ = nullptr;
};

bool isEpisodeDir(const fs::path& dir) {
  return fs::exists(dir / internal::kEpisodeJson) || fs::exists(dir / internal::kStepsCsv);
}

void invalid(const std::string& what) { throw std::invalid_argument("EpisodeWriter::write: " + what); }

void requireFinite(float v, const std::string& what) {
  if (!std::isfinite(v)) invalid(what + " is not finite; detections.jsonl can hold finite numbers only");
}

}  // namespace

struct EpisodeWriter::Impl {
  std::string dir;
  fs::path root;
  SensorSuite suite;
  EpisodeInfo info;
  Json sensors_json;
  TextFile steps, odometry, lidar, depth, detections, aoa, truth, truth_people;
  std::vector<std::unique_ptr<TextFile>> depth_files;
  std::vector<std::int64_t> depth_offsets;
  std::unique_ptr<SigmfAoaWriter> sigmf;
  std::vector<std::string> files;  // every file written, relative to root
  std::int64_t steps_written = 0;
  std::int64_t n_odometry = 0, n_lidar = 0, n_depth = 0, n_detections = 0, n_aoa = 0, n_people = 0;
  std::optional<bool> has_truth;
  std::optional<Pose2> X_WO;  // the odometry frame's pose in W, from the first step's ground truth
  bool finished = false;
  bool failed = false;
  std::string line;  // reused line buffer

  std::string path(const std::string& rel) const { return (root / rel).string(); }
  void openText(TextFile& f, const char* rel, const char* header) {
    f.open(path(rel), header);
    files.emplace_back(rel);
  }
  void writeStep(const VelocityCommand& command, const SensorFrame& frame, const GroundTruth* truth);
  void writeLidar(std::int64_t step, const LidarScan& scan);
};

EpisodeWriter::EpisodeWriter(const std::string& dir, const SensorSuite& suite, const EpisodeInfo& info)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.dir = dir;
  m.root = fs::path(dir);
  m.suite = suite;
  m.info = info;
  if (info.step_ns <= 0)
    throw std::invalid_argument("EpisodeWriter: info.step_ns must be > 0, got " + std::to_string(info.step_ns));
  m.sensors_json = internal::suiteToJson(suite);  // throws invalid_argument on non-finite numbers

  std::error_code ec;
  if (fs::exists(m.root, ec)) {
    if (!fs::is_directory(m.root, ec)) throw InputError(dir + ": exists and is not a folder");
    if (!fs::is_empty(m.root, ec)) {
      if (!isEpisodeDir(m.root))
        throw InputError(dir + ": exists, is not empty and is not an episode folder; refusing to overwrite it");
      for (const char* entry : internal::kEpisodeEntries) {
        fs::remove_all(m.root / entry, ec);
        if (ec) throw InputError(m.path(entry) + ": cannot delete the old episode's file: " + ec.message());
      }
    }
  } else {
    fs::create_directories(m.root, ec);
    if (ec) throw InputError(dir + ": cannot create folder: " + ec.message());
  }
  for (const char* sub : {internal::kLidarDir, internal::kDepthDir}) {
    fs::create_directories(m.root / sub, ec);
    if (ec) throw InputError(m.path(sub) + ": cannot create folder: " + ec.message());
  }

  m.openText(m.steps, internal::kStepsCsv, internal::kStepsHeader);
  m.openText(m.odometry, internal::kOdometryCsv, internal::kOdometryHeader);
  m.openText(m.lidar, internal::kLidarCsv, internal::kLidarHeader);
  m.openText(m.depth, internal::kDepthCsv, internal::kDepthHeader);
  m.openText(m.detections, internal::kDetectionsJsonl, nullptr);
  m.openText(m.aoa, internal::kAoaCsv, internal::kAoaHeader);
  for (std::size_t c = 0; c < suite.cameras.size(); ++c) {
    m.depth_files.push_back(std::make_unique<TextFile>());
    const std::string rel = internal::depthName(static_cast<int>(c));
    m.depth_files.back()->open(m.path(rel), nullptr);
    m.files.push_back(rel);
    m.depth_offsets.push_back(0);
  }
  if (suite.has_aoa) {
    AoaRecordingInfo header;
    header.datatype = SigmfDatatype::kCf32Le;
    header.sample_rate_hz = suite.aoa.sample_rate_hz;
    header.schedule = suite.aoa.schedule;
    header.schedule.first_slot_start = 0;
    header.geometry = suite.aoa.geometry;
    header.cycle_interval_s = 0;
    header.description = "leash episode " + info.name + ": AoA cycles (times in aoa.csv)";
    header.author = "leash";
    m.sigmf = std::make_unique<SigmfAoaWriter>(m.path(internal::kAoaSigmfBase), header);
    m.files.emplace_back("aoa.sigmf-data");
    m.files.emplace_back("aoa.sigmf-meta");
  }
}

EpisodeWriter::~EpisodeWriter() = default;

std::int64_t EpisodeWriter::stepsWritten() const { return impl_->steps_written; }
const std::string& EpisodeWriter::dir() const { return impl_->dir; }

void EpisodeWriter::write(const VelocityCommand& command, const SensorFrame& frame, const GroundTruth* truth) {
  Impl& m = *impl_;
  if (m.finished) throw std::logic_error("EpisodeWriter::write: called after finish()");
  if (m.failed) throw std::logic_error("EpisodeWriter::write: a previous write failed; the episode is unusable");
  try {
    m.writeStep(command, frame, truth);
  } catch (...) {
    m.failed = true;
    throw;
  }
}

void EpisodeWriter::Impl::writeLidar(std::int64_t step, const LidarScan& scan) {
  if (scan.num_rings <= 0 || scan.azimuth_steps <= 0)
    invalid("LiDAR scan " + std::to_string(n_lidar) + " has num_rings " + std::to_string(scan.num_rings) +
            " and azimuth_steps " + std::to_string(scan.azimuth_steps) + "; both must be > 0");
  const std::size_t n = static_cast<std::size_t>(scan.num_rings) * static_cast<std::size_t>(scan.azimuth_steps);
  if (scan.points.size() != n)
    invalid("LiDAR scan " + std::to_string(n_lidar) + " has " + std::to_string(scan.points.size()) +
            " points, num_rings * azimuth_steps = " + std::to_string(n));
  pcl::PCLPointCloud2 cloud;
  cloud.width = static_cast<std::uint32_t>(scan.num_rings);
  cloud.height = static_cast<std::uint32_t>(scan.azimuth_steps);
  cloud.is_bigendian = false;
  cloud.is_dense = false;
  cloud.point_step = static_cast<std::uint32_t>(internal::kPcdPointBytes);
  cloud.row_step = cloud.point_step * cloud.width;
  auto field = [&](const char* name, std::uint32_t offset, std::uint8_t type) {
    pcl::PCLPointField f;
    f.name = name;
    f.offset = offset;
    f.datatype = type;
    f.count = 1;
    cloud.fields.push_back(f);
  };
  field("x", 0, pcl::PCLPointField::FLOAT32);
  field("y", 4, pcl::PCLPointField::FLOAT32);
  field("z", 8, pcl::PCLPointField::FLOAT32);
  field("range", 12, pcl::PCLPointField::FLOAT32);
  field("azimuth", 16, pcl::PCLPointField::FLOAT32);
  field("ring", 20, pcl::PCLPointField::UINT16);
  field("valid", 22, pcl::PCLPointField::UINT8);
  field("hit_id", 23, pcl::PCLPointField::INT32);
  cloud.data.resize(n * internal::kPcdPointBytes);
  unsigned char* out = cloud.data.data();
  for (const LidarPoint& p : scan.points) {
    // Host order is little-endian on every platform leash builds for (x86-64, aarch64); PCL writes
    // the bytes as given.
    std::memcpy(out + 0, &p.x, 4);
    std::memcpy(out + 4, &p.y, 4);
    std::memcpy(out + 8, &p.z, 4);
    std::memcpy(out + 12, &p.range_m, 4);
    std::memcpy(out + 16, &p.azimuth_rad, 4);
    std::memcpy(out + 20, &p.ring, 2);
    out[22] = p.valid ? 1 : 0;
    std::memcpy(out + 23, &p.hit_id, 4);
    out += internal::kPcdPointBytes;
  }
  const std::string rel = internal::pcdName(n_lidar);
  pcl::PCDWriter writer;
  if (writer.writeBinary(path(rel), cloud) != 0) throw InputError(path(rel) + ": cannot write PCD file");
  files.push_back(rel);

  line.clear();
  appendInt(line, n_lidar);
  line += ',';
  appendInt(line, step);
  line += ',';
  appendInt(line, scan.t_ns);
  line += ',';
  appendInt(line, scan.num_rings);
  line += ',';
  appendInt(line, scan.azimuth_steps);
  line += ',';
  line += rel;
  line += '\n';
  lidar.write(line);
  ++n_lidar;
}

void EpisodeWriter::Impl::writeStep(const VelocityCommand& command, const SensorFrame& frame,
                                    const GroundTruth* gt) {
  const std::int64_t k = steps_written;
  const TimeNs expected = info.start_ns + (k + 1) * info.step_ns;
  if (frame.t_ns != expected)
    invalid("step " + std::to_string(k) + " frame t_ns " + std::to_string(frame.t_ns) +
            " is not start_ns + (step + 1) * step_ns = " + std::to_string(expected));
  if (has_truth && *has_truth != (gt != nullptr))
    invalid("step " + std::to_string(k) + (gt ? " has ground truth but earlier steps had none"
                                              : " has no ground truth but earlier steps had it"));
  if (gt && X_WO && !(gt->X_WO.x == X_WO->x && gt->X_WO.y == X_WO->y && gt->X_WO.yaw == X_WO->yaw))
    invalid("step " + std::to_string(k) + " ground truth X_WO differs from the first step's (the format holds one "
            "odometry frame per episode)");
  if (gt && !X_WO) {
    (void)internal::pose2ToJson(gt->X_WO, "truth_X_WO");  // refuses a non-finite pose before anything is written
    X_WO = gt->X_WO;
  }
  has_truth = gt != nullptr;
  // Check everything that can be refused before writing anything of this step.
  for (const CameraDepthFrame& d : frame.depth) {
    if (d.camera < 0 || d.camera >= static_cast<int>(suite.cameras.size()))
      invalid("depth image of camera " + std::to_string(d.camera) + ", but the suite has " +
              std::to_string(suite.cameras.size()) + " cameras");
    if (d.image.width < 0 || d.image.height < 0 ||
        d.image.depth_m.size() != static_cast<std::size_t>(d.image.width) * static_cast<std::size_t>(d.image.height))
      invalid("depth image of camera " + std::to_string(d.camera) + " has " + std::to_string(d.image.depth_m.size()) +
              " values for " + std::to_string(d.image.width) + " x " + std::to_string(d.image.height) + " pixels");
  }
  for (const DetectionFrame& d : frame.detections) {
    if (d.camera < 0 || d.camera >= static_cast<int>(suite.cameras.size()))
      invalid("detections of camera " + std::to_string(d.camera) + ", but the suite has " +
              std::to_string(suite.cameras.size()) + " cameras");
    for (const Detection2D& b : d.detections) {
      requireFinite(b.u_min, "a detection's u_min");
      requireFinite(b.v_min, "a detection's v_min");
      requireFinite(b.u_max, "a detection's u_max");
      requireFinite(b.v_max, "a detection's v_max");
      requireFinite(b.score, "a detection's score");
    }
  }
  if (!frame.aoa.empty() && !sigmf) invalid("an AoA cycle, but the suite has no AoA sensor (has_aoa false)");
  const int cycle_samples = suite.aoa.schedule.cycleSamples();
  for (const AoaCycle& c : frame.aoa) {
    if (c.sample_rate_hz != suite.aoa.sample_rate_hz)
      invalid("an AoA cycle at " + std::to_string(c.sample_rate_hz) + " Hz, the suite's sample rate is " +
              std::to_string(suite.aoa.sample_rate_hz) + " Hz");
    if (c.ch0.size() != static_cast<std::size_t>(cycle_samples) || c.ch1.size() != c.ch0.size())
      invalid("an AoA cycle with " + std::to_string(c.ch0.size()) + " / " + std::to_string(c.ch1.size()) +
              " samples, the schedule's cycle has " + std::to_string(cycle_samples));
    if (!std::isfinite(c.center_frequency_hz)) invalid("an AoA cycle's center_frequency_hz is not finite");
  }

  for (const Odometry& o : frame.odometry) {
    line.clear();
    appendInt(line, k);
    line += ',';
    appendInt(line, o.t_ns);
    for (double v : {o.X_OR.x, o.X_OR.y, o.X_OR.yaw, o.vx_mps, o.vy_mps, o.yaw_rate_radps}) {
      line += ',';
      appendDouble(line, v);
    }
    line += '\n';
    odometry.write(line);
    ++n_odometry;
  }
  for (const LidarScan& s : frame.lidar) writeLidar(k, s);
  for (const CameraDepthFrame& d : frame.depth) {
    const auto c = static_cast<std::size_t>(d.camera);
    line.clear();
    appendInt(line, k);
    line += ',';
    appendInt(line, d.image.t_ns);
    line += ',';
    appendInt(line, d.camera);
    line += ',';
    appendInt(line, d.image.width);
    line += ',';
    appendInt(line, d.image.height);
    line += ',';
    appendInt(line, depth_offsets[c]);
    line += '\n';
    depth.write(line);
    depth_files[c]->writeRaw(d.image.depth_m.data(), d.image.depth_m.size() * sizeof(float));
    depth_offsets[c] += static_cast<std::int64_t>(d.image.depth_m.size() * sizeof(float));
    ++n_depth;
  }
  for (const DetectionFrame& d : frame.detections) {
    Json boxes = Json::array();
    for (const Detection2D& b : d.detections)
      boxes.push_back(Json{{"u_min", b.u_min},
                           {"v_min", b.v_min},
                           {"u_max", b.u_max},
                           {"v_max", b.v_max},
                           {"score", b.score},
                           {"class_id", b.class_id},
                           {"truth_id", b.truth_id}});
    Json j{{"step", k}, {"t_ns", d.t_ns}, {"camera", d.camera}, {"detections", std::move(boxes)}};
    detections.write(j.dump() + '\n');
    ++n_detections;
  }
  for (const AoaCycle& c : frame.aoa) {
    const std::int64_t first = sigmf->samplesWritten();
    sigmf->writeCycle(c);
    line.clear();
    appendInt(line, n_aoa);
    line += ',';
    appendInt(line, k);
    line += ',';
    appendInt(line, c.t_ns);
    line += ',';
    appendDouble(line, c.sample_rate_hz);
    line += ',';
    appendDouble(line, c.center_frequency_hz);
    line += ',';
    appendInt(line, first);
    line += '\n';
    aoa.write(line);
    ++n_aoa;
  }
  if (gt) {
    if (!truth.isOpen()) {
      openText(truth, internal::kTruthCsv, internal::kTruthHeader);
      openText(truth_people, internal::kTruthPeopleCsv, internal::kTruthPeopleHeader);
    }
    line.clear();
    appendInt(line, k);
    line += ',';
    appendInt(line, gt->t_ns);
    for (double v : {gt->X_WR.x, gt->X_WR.y, gt->X_WR.yaw, gt->v_R.vx_mps, gt->v_R.vy_mps, gt->v_R.yaw_rate_radps}) {
      line += ',';
      appendDouble(line, v);
    }
    line += ',';
    appendInt(line, gt->leader_id);
    for (double v : {gt->p_W_beacon.x(), gt->p_W_beacon.y(), gt->p_W_beacon.z(), gt->clearance_static_m,
                     gt->clearance_people_m}) {
      line += ',';
      appendDouble(line, v);
    }
    line += gt->collision_static ? ",1" : ",0";
    line += gt->collision_people ? ",1," : ",0,";
    appendInt(line, static_cast<std::int64_t>(gt->people.size()));
    line += '\n';
    truth.write(line);
    for (const PersonTruth& p : gt->people) {
      line.clear();
      appendInt(line, k);
      line += ',';
      appendInt(line, p.id);
      for (double v : {p.p_W.x(), p.p_W.y(), p.v_W.x(), p.v_W.y(), p.radius_m, p.height_m}) {
        line += ',';
        appendDouble(line, v);
      }
      line += p.is_leader ? ",1\n" : ",0\n";
      truth_people.write(line);
      ++n_people;
    }
  }
  line.clear();
  appendInt(line, k);
  line += ',';
  appendInt(line, frame.t_ns);
  for (double v : {command.vx_mps, command.vy_mps, command.yaw_rate_radps}) {
    line += ',';
    appendDouble(line, v);
  }
  for (std::size_t n : {frame.odometry.size(), frame.lidar.size(), frame.depth.size(), frame.detections.size(),
                        frame.aoa.size()}) {
    line += ',';
    appendInt(line, static_cast<std::int64_t>(n));
  }
  line += '\n';
  steps.write(line);
  ++steps_written;
}

void EpisodeWriter::finish() {
  Impl& m = *impl_;
  if (m.finished) return;
  if (m.failed) throw std::logic_error("EpisodeWriter::finish: a previous write failed; the episode is unusable");
  m.failed = true;  // until this function completes
  for (TextFile* f : {&m.steps, &m.odometry, &m.lidar, &m.depth, &m.detections, &m.aoa, &m.truth, &m.truth_people})
    f->close();
  for (auto& f : m.depth_files) f->close();
  if (m.sigmf) {
    // A recording without cycles still needs one capture with core:frequency for the SigMF reader.
    if (m.n_aoa == 0) m.sigmf->beginCapture(m.suite.aoa.center_frequency_hz, std::nullopt, std::nullopt);
    m.sigmf->finish();
  }

  Json j;
  j["format"] = internal::kEpisodeFormatName;
  j["format_version"] = kEpisodeFormatVersion;
  j["info"] = internal::infoToJson(m.info);
  j["num_steps"] = m.steps_written;
  j["has_ground_truth"] = m.has_truth.value_or(false);
  if (m.X_WO) j["truth_X_WO"] = internal::pose2ToJson(*m.X_WO, "truth_X_WO");
  j["counts"] = Json{{"odometry", m.n_odometry}, {"lidar", m.n_lidar},   {"depth", m.n_depth},
                     {"detections", m.n_detections}, {"aoa", m.n_aoa}, {"truth_people", m.n_people}};
  Json files = Json::object();
  for (const std::string& rel : m.files) {
    std::error_code ec;
    const std::uintmax_t size = fs::file_size(m.root / rel, ec);
    if (ec) throw InputError(m.path(rel) + ": cannot read its size: " + ec.message());
    files[rel] = static_cast<std::uint64_t>(size);
  }
  j["files"] = std::move(files);
  j["sensors"] = m.sensors_json;

  const std::string tmp = m.path("episode.json.tmp");
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw InputError(tmp + ": cannot create file: " + std::strerror(errno));
    out << j.dump(2) << '\n';
    out.close();
    if (!out) throw InputError(tmp + ": cannot write: " + std::strerror(errno));
  }
  std::error_code ec;
  fs::rename(tmp, m.root / internal::kEpisodeJson, ec);
  if (ec) throw InputError(m.path(internal::kEpisodeJson) + ": cannot write: " + ec.message());
  m.failed = false;
  m.finished = true;
}

}  // namespace leash::recorded

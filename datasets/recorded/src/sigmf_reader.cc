#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "leash/core/angles.h"
#include "leash/core/error.h"
#include "leash/recorded/sigmf.h"
#include "sigmf_internal.h"

namespace leash::recorded {
namespace {

using Json = nlohmann::json;
constexpr std::int64_t kInt64Max = std::numeric_limits<std::int64_t>::max();
/// Latest cycle time the reader indexes [s]: the int64 ns clock ends at 9.2e9 s.
constexpr double kMaxCycleTimeS = 1e9;

/// Reads and validates the metadata; every error is an InputError starting with the meta path.
class MetaParser {
 public:
  explicit MetaParser(std::string path) : path_(std::move(path)) {}

  [[noreturn]] void fail(const std::string& field, const std::string& what) const {
    throw InputError(path_ + ": " + field + ": " + what);
  }
  [[noreturn]] void missing(const std::string& field) const {
    throw InputError(path_ + ": missing required field '" + field + "'");
  }

  static std::string show(const Json& v) {
    std::string s = v.dump();
    if (s.size() > 60) s = s.substr(0, 57) + "...";
    return s;
  }
  static const Json* find(const Json& obj, const char* key) {
    const auto it = obj.find(key);
    return it == obj.end() ? nullptr : &*it;
  }
  const Json& require(const Json& obj, const std::string& where, const char* key) const {
    const Json* v = find(obj, key);
    if (!v) missing(where + "." + key);
    return *v;
  }

  /// An integer in [lo, hi]; integral floating-point values (1024.0) are accepted.
  std::int64_t toInt(const Json& v, const std::string& field, std::int64_t lo, std::int64_t hi) const {
    const std::string expect = hi == kInt64Max ? "an integer >= " + std::to_string(lo)
                                               : "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
    std::int64_t x = 0;
    if (v.is_number_unsigned()) {
      const auto u = v.get<std::uint64_t>();
      if (u > static_cast<std::uint64_t>(kInt64Max)) fail(field, "expected " + expect + ", got " + show(v));
      x = static_cast<std::int64_t>(u);
    } else if (v.is_number_integer()) {
      x = v.get<std::int64_t>();
    } else if (v.is_number_float()) {
      const double d = v.get<double>();
      if (!(std::isfinite(d) && d == std::floor(d) && std::fabs(d) < 9.0e18))
        fail(field, "expected " + expect + ", got " + show(v));
      x = static_cast<std::int64_t>(d);
    } else {
      fail(field, "expected " + expect + ", got " + show(v));
    }
    if (x < lo || x > hi) fail(field, "expected " + expect + ", got " + show(v));
    return x;
  }
  double toDouble(const Json& v, const std::string& field) const {
    if (!v.is_number()) fail(field, "expected a number, got " + show(v));
    const double d = v.get<double>();
    if (!std::isfinite(d)) fail(field, "expected a finite number, got " + show(v));
    return d;
  }
  std::string toString(const Json& v, const std::string& field) const {
    if (!v.is_string()) fail(field, "expected a string, got " + show(v));
    return v.get<std::string>();
  }
  const Json& toObject(const Json& v, const std::string& field) const {
    if (!v.is_object()) fail(field, "expected a JSON object, got " + show(v));
    return v;
  }
  const Json& toArray(const Json& v, const std::string& field) const {
    if (!v.is_array()) fail(field, "expected a JSON array, got " + show(v));
    return v;
  }

  /// The version's major number ("1.2.0" -> 1), or -1 if it is not X.Y.Z.
  static int majorVersion(const std::string& version) {
    int major = -1, minor = -1, patch = -1;
    char tail = 0;
    std::istringstream in(version);
    in >> major;
    if (!in || in.get() != '.') return -1;
    in >> minor;
    if (!in || in.get() != '.') return -1;
    in >> patch;
    if (!in || major < 0 || minor < 0 || patch < 0 || (in >> tail)) return -1;
    return major;
  }

  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

std::string readMetadataFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open metadata file: " + std::strerror(errno));
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw InputError(path + ": cannot read metadata file: " + std::strerror(errno));
  return ss.str();
}

/// nlohmann's "[json.exception.parse_error.101] parse error at line 3, column 5: ..." without the
/// bracketed id.
std::string parseErrorText(const std::string& what) {
  if (!what.empty() && what[0] == '[') {
    const auto close = what.find("] ");
    if (close != std::string::npos) return what.substr(close + 2);
  }
  return what;
}

/// Parses a `bearing` object into leash's convention.
void parseBearing(const MetaParser& p, const Json& b, const std::string& field, SigmfCapture& c) {
  p.toObject(b, field);
  if (const Json* az = MetaParser::find(b, "azimuth"))
    c.bearing_rad = bearingFromSigmfAzimuth(p.toDouble(*az, field + ".azimuth"));
  if (const Json* el = MetaParser::find(b, "elevation"))
    c.elevation_rad = deg2rad(p.toDouble(*el, field + ".elevation"));
}

/// Parses `spatial:element_geometry`; a geometry with any `unknown` point is left empty.
void parseGeometry(const MetaParser& p, const Json& g, const std::string& field, std::int64_t num_elements,
                   SigmfCapture& c) {
  p.toArray(g, field);
  if (static_cast<std::int64_t>(g.size()) != num_elements)
    p.fail(field, "expected " + std::to_string(num_elements) + " cartesian_points (spatial:num_elements), got " +
                      std::to_string(g.size()));
  std::vector<Eigen::Vector3d> points;
  bool unknown = false;
  for (std::size_t i = 0; i < g.size(); ++i) {
    const std::string f = field + "[" + std::to_string(i) + "]";
    const Json& e = g[i];
    const std::string expect = "expected a cartesian_point {\"point\": [x, y, z]} or {\"unknown\": true}, got ";
    if (!e.is_object()) p.fail(f, expect + MetaParser::show(e));
    if (const Json* pt = MetaParser::find(e, "point")) {
      if (!pt->is_array() || pt->size() != 3) p.fail(f + ".point", "expected [x, y, z] in metres, got " + MetaParser::show(*pt));
      points.emplace_back(p.toDouble((*pt)[0], f + ".point[0]"), p.toDouble((*pt)[1], f + ".point[1]"),
                          p.toDouble((*pt)[2], f + ".point[2]"));
    } else if (const Json* u = MetaParser::find(e, "unknown"); u && u->is_boolean() && u->get<bool>()) {
      unknown = true;
    } else {
      p.fail(f, expect + MetaParser::show(e));
    }
  }
  if (!unknown) c.element_geometry = std::move(points);
}

}  // namespace

SigmfAoaReader::SigmfAoaReader(const std::string& meta_path) {
  const internal::SigmfPaths paths = internal::sigmfPaths(meta_path);
  meta_path_ = paths.meta;
  data_path_ = paths.data;
  const MetaParser p(meta_path_);
  AoaRecordingInfo& info = info_;

  const std::string text = readMetadataFile(meta_path_);
  Json meta;
  try {
    meta = Json::parse(text);
  } catch (const Json::exception& e) {
    // parse_error for syntax, out_of_range for a number beyond double range (1e999).
    throw InputError(meta_path_ + ": invalid JSON: " + parseErrorText(e.what()));
  }

  std::int64_t offset = 0;
  std::vector<std::int64_t> capture_starts_abs;
  struct AnnotationSpan {
    std::int64_t start, count;
    bool has_count;
  };
  std::vector<AnnotationSpan> annotations;
  try {
    if (!meta.is_object()) throw InputError(meta_path_ + ": expected a JSON object at the top level, got " + MetaParser::show(meta));
    // The three top-level values SigMF requires.
    auto top = [&](const char* key) -> const Json& {
      const Json* v = MetaParser::find(meta, key);
      if (!v) p.missing(key);
      return *v;
    };
    const Json& g = p.toObject(top("global"), "global");
    const Json& captures = p.toArray(top("captures"), "captures");
    const Json& annots = p.toArray(top("annotations"), "annotations");

    // core:version and core:datatype (both required by SigMF).
    const std::string version = p.toString(p.require(g, "global", "core:version"), "global.core:version");
    if (MetaParser::majorVersion(version) != 1)
      p.fail("global.core:version", "expected a SigMF 1.x.y version, got \"" + version + "\"");
    const std::string datatype = p.toString(p.require(g, "global", "core:datatype"), "global.core:datatype");
    if (datatype == "cf32_le")
      info.datatype = SigmfDatatype::kCf32Le;
    else if (datatype == "ci16_le")
      info.datatype = SigmfDatatype::kCi16Le;
    else
      p.fail("global.core:datatype", "unsupported datatype \"" + datatype + "\"; supported: cf32_le, ci16_le");

    // Extensions: every namespace used must be declared; required ones must be known to leash.
    std::set<std::string> declared{"core"};
    std::string spatial_version, tdm_version;
    if (const Json* ext = MetaParser::find(g, "core:extensions")) {
      p.toArray(*ext, "global.core:extensions");
      for (std::size_t i = 0; i < ext->size(); ++i) {
        const std::string f = "global.core:extensions[" + std::to_string(i) + "]";
        const Json& e = (*ext)[i];
        const Json* name = e.is_object() ? MetaParser::find(e, "name") : nullptr;
        const Json* ver = e.is_object() ? MetaParser::find(e, "version") : nullptr;
        const Json* opt = e.is_object() ? MetaParser::find(e, "optional") : nullptr;
        if (!name || !name->is_string() || !ver || !ver->is_string() || !opt || !opt->is_boolean())
          p.fail(f, "expected {\"name\": string, \"version\": string, \"optional\": boolean}, got " + MetaParser::show(e));
        const std::string n = name->get<std::string>();
        declared.insert(n);
        if (n == "spatial")
          spatial_version = ver->get<std::string>();
        else if (n == "leash_tdm")
          tdm_version = ver->get<std::string>();
        else if (!opt->get<bool>())
          p.fail(f, "extension '" + n + "' is required (optional: false) but leash supports only spatial 1.x and leash_tdm 1.x");
      }
    }
    auto checkNamespaces = [&](const Json& obj, const std::string& where) {
      if (!obj.is_object()) return;
      for (auto it = obj.begin(); it != obj.end(); ++it) {
        const std::string& key = it.key();
        const auto colon = key.find(':');
        if (colon == std::string::npos) continue;
        const std::string ns = key.substr(0, colon);
        if (!declared.count(ns))
          p.fail(where + "." + key, "uses extension namespace '" + ns + "', which global.core:extensions does not declare");
      }
    };
    checkNamespaces(g, "global");
    for (std::size_t i = 0; i < captures.size(); ++i) checkNamespaces(captures[i], "captures[" + std::to_string(i) + "]");
    for (std::size_t i = 0; i < annots.size(); ++i) checkNamespaces(annots[i], "annotations[" + std::to_string(i) + "]");
    if (tdm_version.empty())
      p.fail("global.core:extensions", "does not declare the leash_tdm extension (the TDM slot schedule), so this is "
                                       "not an AoA recording of the switched array");
    if (MetaParser::majorVersion(tdm_version) != 1)
      p.fail("global.core:extensions", "leash_tdm version \"" + tdm_version + "\" is not supported (expected 1.x.y)");
    if (spatial_version.empty())
      p.fail("global.core:extensions", "does not declare the spatial extension (array geometry)");
    if (MetaParser::majorVersion(spatial_version) != 1)
      p.fail("global.core:extensions", "spatial version \"" + spatial_version + "\" is not supported (expected 1.x.y)");

    // Core global fields leash needs.
    if (const Json* v = MetaParser::find(g, "core:dataset"))
      p.fail("global.core:dataset", "non-conforming datasets are not supported (expected NAME.sigmf-data beside "
                                    "NAME.sigmf-meta), got " + MetaParser::show(*v));
    if (const Json* v = MetaParser::find(g, "core:metadata_only"); v && v->is_boolean() && v->get<bool>())
      p.fail("global.core:metadata_only", "the recording is distributed without its samples");
    const std::int64_t num_channels =
        MetaParser::find(g, "core:num_channels") ? p.toInt(g["core:num_channels"], "global.core:num_channels", 1, kInt64Max) : 1;
    if (num_channels != 2)
      p.fail("global.core:num_channels", "expected 2 (channel 0 the switched array port, channel 1 the reference antenna), got " +
                                             std::to_string(num_channels));
    info.sample_rate_hz = p.toDouble(p.require(g, "global", "core:sample_rate"), "global.core:sample_rate");
    if (!(info.sample_rate_hz > 0))
      p.fail("global.core:sample_rate", "expected a number > 0 (Hz), got " + MetaParser::show(g["core:sample_rate"]));
    if (const Json* v = MetaParser::find(g, "core:offset")) offset = p.toInt(*v, "global.core:offset", 0, kInt64Max);
    if (const Json* v = MetaParser::find(g, "core:description")) info.description = p.toString(*v, "global.core:description");
    if (const Json* v = MetaParser::find(g, "core:author")) info.author = p.toString(*v, "global.core:author");
    if (const Json* v = MetaParser::find(g, "core:hw")) info.hw = p.toString(*v, "global.core:hw");

    // spatial global fields.
    const std::int64_t num_elements =
        p.toInt(p.require(g, "global", "spatial:num_elements"), "global.spatial:num_elements", 2, 4096);
    const std::int64_t channel_index =
        p.toInt(p.require(g, "global", "spatial:channel_index"), "global.spatial:channel_index", 0, kInt64Max);
    if (channel_index != 0)
      p.fail("global.spatial:channel_index", "expected 0 (the dataset holds all channels; leash_tdm maps them to elements), got " +
                                                 std::to_string(channel_index));

    // leash_tdm schedule.
    TdmSchedule& s = info.schedule;
    s.slot_samples = static_cast<int>(
        p.toInt(p.require(g, "global", "leash_tdm:slot_samples"), "global.leash_tdm:slot_samples", 2, 1 << 30));
    s.settle_samples = static_cast<int>(p.toInt(p.require(g, "global", "leash_tdm:settle_samples"),
                                                "global.leash_tdm:settle_samples", 0, s.slot_samples - 1));
    const Json& seq = p.toArray(p.require(g, "global", "leash_tdm:sequence"), "global.leash_tdm:sequence");
    if (seq.empty() || seq.size() > 4096)
      p.fail("global.leash_tdm:sequence", "expected 1 to 4096 element indices, got " + std::to_string(seq.size()));
    s.sequence.clear();
    for (std::size_t i = 0; i < seq.size(); ++i)
      s.sequence.push_back(static_cast<int>(
          p.toInt(seq[i], "global.leash_tdm:sequence[" + std::to_string(i) + "]", 0, num_elements - 1)));
    if (static_cast<std::int64_t>(s.slot_samples) * static_cast<std::int64_t>(s.sequence.size()) >
        std::numeric_limits<int>::max())
      p.fail("global.leash_tdm:sequence", "a cycle of " + std::to_string(s.sequence.size()) + " slots x " +
                                              std::to_string(s.slot_samples) + " samples is too long");
    const std::int64_t fss_abs =
        p.toInt(p.require(g, "global", "leash_tdm:first_slot_start"), "global.leash_tdm:first_slot_start", offset, kInt64Max);
    s.first_slot_start = fss_abs - offset;
    s.reference_element = static_cast<int>(p.toInt(p.require(g, "global", "leash_tdm:reference_element"),
                                                   "global.leash_tdm:reference_element", 0, num_elements - 1));
    if (const Json* v = MetaParser::find(g, "leash_tdm:cycle_interval_s")) {
      info.cycle_interval_s = p.toDouble(*v, "global.leash_tdm:cycle_interval_s");
      const double cycle_s = s.cycleSamples() / info.sample_rate_hz;
      if (info.cycle_interval_s < 0 || (info.cycle_interval_s > 0 && info.cycle_interval_s < cycle_s * (1 - 1e-9))) {
        std::ostringstream m;
        m << "expected 0 (contiguous) or at least the cycle duration " << cycle_s << " s, got " << MetaParser::show(*v);
        p.fail("global.leash_tdm:cycle_interval_s", m.str());
      }
    }
    if (const Json* v = MetaParser::find(g, "leash_tdm:ci16_scale")) {
      info.ci16_scale = p.toDouble(*v, "global.leash_tdm:ci16_scale");
      if (!(info.ci16_scale > 0)) p.fail("global.leash_tdm:ci16_scale", "expected a number > 0, got " + MetaParser::show(*v));
    }

    // Captures: ascending sample_start, a centre frequency each, optional geometry and ground truth.
    // An empty array means one segment at sample 0 (SigMF 1.2), which then lacks core:frequency.
    if (captures.empty()) p.missing("captures[0].core:frequency");
    for (std::size_t i = 0; i < captures.size(); ++i) {
      const std::string where = "captures[" + std::to_string(i) + "]";
      const Json& cj = p.toObject(captures[i], where);
      SigmfCapture c;
      const std::int64_t start =
          p.toInt(p.require(cj, where, "core:sample_start"), where + ".core:sample_start", offset, kInt64Max);
      if (i > 0 && start <= capture_starts_abs.back())
        p.fail(where + ".core:sample_start", "expected captures sorted by ascending core:sample_start, got " +
                                                 std::to_string(start) + " after " + std::to_string(capture_starts_abs.back()));
      capture_starts_abs.push_back(start);
      c.sample_start = start - offset;
      c.frequency_hz = p.toDouble(p.require(cj, where, "core:frequency"), where + ".core:frequency");
      if (!(c.frequency_hz > 0))
        p.fail(where + ".core:frequency", "expected the receiver centre frequency > 0 Hz, got " + MetaParser::show(cj["core:frequency"]));
      if (const Json* v = MetaParser::find(cj, "core:datetime")) c.datetime = p.toString(*v, where + ".core:datetime");
      if (const Json* v = MetaParser::find(cj, "spatial:element_geometry"))
        parseGeometry(p, *v, where + ".spatial:element_geometry", num_elements, c);
      if (const Json* v = MetaParser::find(cj, "spatial:emitter_bearing"))
        parseBearing(p, *v, where + ".spatial:emitter_bearing", c);
      info.captures.push_back(std::move(c));
    }
    for (std::size_t i = 0; i < annots.size(); ++i) {
      const std::string where = "annotations[" + std::to_string(i) + "]";
      const Json& aj = p.toObject(annots[i], where);
      AnnotationSpan a{};
      a.start = p.toInt(p.require(aj, where, "core:sample_start"), where + ".core:sample_start", offset, kInt64Max);
      if (const Json* v = MetaParser::find(aj, "core:sample_count")) {
        a.count = p.toInt(*v, where + ".core:sample_count", 0, kInt64Max - a.start);
        a.has_count = true;
      }
      annotations.push_back(a);
    }

    // Geometry: the first capture that carries a complete one.
    for (const SigmfCapture& c : info.captures)
      if (!c.element_geometry.empty()) {
        info.geometry.p_AE = c.element_geometry;
        break;
      }
    if (info.geometry.p_AE.empty())
      p.fail("captures", "no capture carries a known spatial:element_geometry (the estimators need the element positions)");
    info.geometry.reference_element = s.reference_element;
  } catch (const Json::exception& e) {
    // Defensive: every access above is type-checked, but a corrupt file must never escape as a
    // library exception.
    throw InputError(meta_path_ + ": malformed metadata: " + e.what());
  }

  // The data file: present, whole samples, memory-mapped read-only.
  const int fd = ::open(data_path_.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw InputError(data_path_ + ": cannot open data file: " + std::strerror(errno));
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    const int err = errno;
    ::close(fd);
    throw InputError(data_path_ + ": cannot read data file: " + (err ? std::strerror(err) : "not a regular file"));
  }
  const auto bytes = static_cast<std::uint64_t>(st.st_size);
  const std::size_t sb = sigmfSampleBytes(info.datatype);
  const std::uint64_t per_index = 2 * sb;
  if (bytes % per_index != 0) {
    ::close(fd);
    throw InputError(data_path_ + ": truncated: " + std::to_string(bytes) + " bytes is not a whole number of samples (" +
                     "2 channels x " + std::to_string(sb) + " bytes of " + sigmfDatatypeName(info.datatype) + " = " +
                     std::to_string(per_index) + " bytes per sample index)");
  }
  info.num_samples = static_cast<std::int64_t>(bytes / per_index);
  if (bytes > 0) {
    void* m = ::mmap(nullptr, static_cast<std::size_t>(bytes), PROT_READ, MAP_PRIVATE, fd, 0);
    if (m == MAP_FAILED) {
      const int err = errno;
      ::close(fd);
      throw InputError(data_path_ + ": cannot memory-map data file: " + std::strerror(err));
    }
    map_ = static_cast<const unsigned char*>(m);
    map_bytes_ = static_cast<std::size_t>(bytes);
  }
  ::close(fd);

  // Metadata that points beyond the data (from here on the destructor must unmap: use a guard).
  try {
    const std::string end_note = " is beyond the end of the data (" + std::to_string(info.num_samples) + " samples in " +
                                 data_path_ + ")";
    if (info.schedule.first_slot_start > info.num_samples)
      p.fail("global.leash_tdm:first_slot_start", std::to_string(info.schedule.first_slot_start + offset) + end_note);
    for (std::size_t i = 0; i < info.captures.size(); ++i)
      if (info.captures[i].sample_start > info.num_samples)
        p.fail("captures[" + std::to_string(i) + "].core:sample_start", std::to_string(capture_starts_abs[i]) + end_note);
    for (std::size_t i = 0; i < annotations.size(); ++i) {
      const AnnotationSpan& a = annotations[i];
      const std::string where = "annotations[" + std::to_string(i) + "]";
      if (a.start - offset > info.num_samples) p.fail(where + ".core:sample_start", std::to_string(a.start) + end_note);
      if (a.has_count && a.start - offset + a.count > info.num_samples)
        p.fail(where, "ends at sample " + std::to_string(a.start + a.count) + " (core:sample_start " +
                          std::to_string(a.start) + " + core:sample_count " + std::to_string(a.count) + "), which" +
                          end_note);
    }
  } catch (...) {
    if (map_) ::munmap(const_cast<unsigned char*>(map_), map_bytes_);
    map_ = nullptr;
    throw;
  }

  // Index every full cycle on the grid that lies wholly inside one capture segment. first_slot_start
  // and every capture start are at most num_samples (checked above), so the grid arithmetic stays far
  // from int64 overflow; the times are checked before they become int64 nanoseconds.
  try {
    const std::int64_t cs = info.schedule.cycleSamples();
    const std::int64_t fss = info.schedule.first_slot_start;
    const double interval_s = info.effectiveCycleIntervalS();
    const double t0_s = static_cast<double>(fss) / info.sample_rate_hz;
    for (std::size_t ci = 0; ci < info.captures.size(); ++ci) {
      const std::int64_t begin = info.captures[ci].sample_start;
      const std::int64_t end = ci + 1 < info.captures.size() ? info.captures[ci + 1].sample_start : info.num_samples;
      std::int64_t k = begin <= fss ? 0 : (begin - fss + cs - 1) / cs;
      for (; end - fss >= (k + 1) * cs; ++k) {
        const double t_s = t0_s + static_cast<double>(k) * interval_s;
        if (!(t_s <= kMaxCycleTimeS)) {
          std::ostringstream m;
          m << meta_path_ << ": cycle " << k << " would start at " << t_s
            << " s (leash_tdm:first_slot_start / core:sample_rate + k x the cycle interval " << interval_s
            << " s), beyond the 1e9 s (about 31 years) of leash's clock";
          throw InputError(m.str());
        }
        cycles_.push_back({fss + k * cs, static_cast<int>(ci), secondsToNs(t_s)});
      }
    }
  } catch (...) {
    if (map_) ::munmap(const_cast<unsigned char*>(map_), map_bytes_);
    map_ = nullptr;
    throw;
  }
}

SigmfAoaReader::~SigmfAoaReader() {
  if (map_) ::munmap(const_cast<unsigned char*>(map_), map_bytes_);
}

void SigmfAoaReader::readCycle(std::size_t k, AoaCycle& out) const {
  if (k >= cycles_.size())
    throw std::out_of_range("SigmfAoaReader::readCycle: cycle " + std::to_string(k) + " of " +
                            std::to_string(cycles_.size()));
  const CycleRef& ref = cycles_[k];
  const auto cs = static_cast<std::size_t>(info_.schedule.cycleSamples());
  out.t_ns = ref.t_ns;
  out.sample_rate_hz = info_.sample_rate_hz;
  out.center_frequency_hz = info_.captures[static_cast<std::size_t>(ref.capture)].frequency_hz;
  out.ch0.resize(cs);
  out.ch1.resize(cs);
  std::complex<float>* c0 = out.ch0.data();
  std::complex<float>* c1 = out.ch1.data();
  if (info_.datatype == SigmfDatatype::kCf32Le) {
    const unsigned char* p = map_ + static_cast<std::size_t>(ref.first_sample) * 16;
    for (std::size_t i = 0; i < cs; ++i, p += 16) {
      c0[i] = {internal::getF32Le(p), internal::getF32Le(p + 4)};
      c1[i] = {internal::getF32Le(p + 8), internal::getF32Le(p + 12)};
    }
  } else {
    const auto inv = static_cast<float>(1.0 / info_.ci16_scale);
    const unsigned char* p = map_ + static_cast<std::size_t>(ref.first_sample) * 8;
    for (std::size_t i = 0; i < cs; ++i, p += 8) {
      c0[i] = {internal::getI16Le(p) * inv, internal::getI16Le(p + 2) * inv};
      c1[i] = {internal::getI16Le(p + 4) * inv, internal::getI16Le(p + 6) * inv};
    }
  }
}

}  // namespace leash::recorded

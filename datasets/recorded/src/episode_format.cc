// Episode format helpers: exact number formatting and the SensorSuite / EpisodeInfo <-> JSON mapping
// (EPISODE_FORMAT.md, "episode.json").
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "episode_internal.h"
#include "leash/core/error.h"

namespace leash::recorded::internal {
namespace {

void appendNonFinite(std::string& out, double v) {
  if (std::isnan(v))
    out += "nan";
  else
    out += v > 0 ? "inf" : "-inf";
}

double finite(double v, const char* field) {
  if (!std::isfinite(v))
    throw std::invalid_argument(std::string("EpisodeWriter: sensors.") + field + " is not finite (" +
                                std::to_string(v) + "); episode.json can hold finite numbers only");
  return v;
}

Json poseToJson(const Pose3& X, const char* field) {
  Json r = Json::array();
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) r.push_back(finite(X.R(i, k), field));
  return Json{{"R", r}, {"p", {finite(X.p.x(), field), finite(X.p.y(), field), finite(X.p.z(), field)}}};
}

Pose3 poseFromJson(const Json& j, const JsonFields& f, const std::string& ctx) {
  f.object(j, ctx);
  Pose3 X;
  const Json& r = f.array(f.member(j, ctx, "R"), ctx + ".R", 9);
  for (int i = 0; i < 9; ++i) X.R(i / 3, i % 3) = f.number(r[static_cast<std::size_t>(i)], ctx + ".R");
  const Json& p = f.array(f.member(j, ctx, "p"), ctx + ".p", 3);
  for (int i = 0; i < 3; ++i) X.p(i) = f.number(p[static_cast<std::size_t>(i)], ctx + ".p");
  return X;
}

}  // namespace

void appendDouble(std::string& out, double v) {
  if (!std::isfinite(v)) return appendNonFinite(out, v);
  char buf[40];
  const int n = std::snprintf(buf, sizeof buf, "%.17g", v);
  out.append(buf, static_cast<std::size_t>(n));
}

void appendFloat(std::string& out, float v) {
  if (!std::isfinite(v)) return appendNonFinite(out, v);
  char buf[40];
  const int n = std::snprintf(buf, sizeof buf, "%.9g", static_cast<double>(v));
  out.append(buf, static_cast<std::size_t>(n));
}

void appendInt(std::string& out, std::int64_t v) {
  char buf[32];
  const int n = std::snprintf(buf, sizeof buf, "%lld", static_cast<long long>(v));
  out.append(buf, static_cast<std::size_t>(n));
}

Json suiteToJson(const SensorSuite& s) {
  Json j;
  j["odometry_rate_hz"] = finite(s.odometry_rate_hz, "odometry_rate_hz");
  j["odometry_latency_ns"] = s.odometry_latency_ns;
  j["has_lidar"] = s.has_lidar;
  const LidarDescription& m = s.lidar.model;
  j["lidar"] = Json{{"model",
                     {{"num_rings", m.num_rings},
                      {"min_elevation_deg", finite(m.min_elevation_deg, "lidar.model.min_elevation_deg")},
                      {"max_elevation_deg", finite(m.max_elevation_deg, "lidar.model.max_elevation_deg")},
                      {"azimuth_step_deg", finite(m.azimuth_step_deg, "lidar.model.azimuth_step_deg")},
                      {"rate_hz", finite(m.rate_hz, "lidar.model.rate_hz")},
                      {"min_range_m", finite(m.min_range_m, "lidar.model.min_range_m")},
                      {"max_range_m", finite(m.max_range_m, "lidar.model.max_range_m")}}},
                    {"X_RL", poseToJson(s.lidar.X_RL, "lidar.X_RL")},
                    {"range_noise_std_m", finite(s.lidar.range_noise_std_m, "lidar.range_noise_std_m")},
                    {"latency_ns", s.lidar.latency_ns}};
  Json cams = Json::array();
  for (const CameraInfo& c : s.cameras) {
    const CameraIntrinsics& k = c.intrinsics;
    cams.push_back(Json{{"name", c.name},
                        {"intrinsics",
                         {{"width", k.width},
                          {"height", k.height},
                          {"fx", finite(k.fx, "cameras[].intrinsics.fx")},
                          {"fy", finite(k.fy, "cameras[].intrinsics.fy")},
                          {"cx", finite(k.cx, "cameras[].intrinsics.cx")},
                          {"cy", finite(k.cy, "cameras[].intrinsics.cy")}}},
                        {"X_RC", poseToJson(c.X_RC, "cameras[].X_RC")},
                        {"rate_hz", finite(c.rate_hz, "cameras[].rate_hz")},
                        {"min_range_m", finite(c.min_range_m, "cameras[].min_range_m")},
                        {"max_range_m", finite(c.max_range_m, "cameras[].max_range_m")},
                        {"latency_ns", c.latency_ns},
                        {"has_detector", c.has_detector},
                        {"detector_latency_ns", c.detector_latency_ns}});
  }
  j["cameras"] = std::move(cams);
  j["has_aoa"] = s.has_aoa;
  Json elements = Json::array();
  for (const Eigen::Vector3d& p : s.aoa.geometry.p_AE)
    elements.push_back({finite(p.x(), "aoa.geometry.p_AE"), finite(p.y(), "aoa.geometry.p_AE"),
                        finite(p.z(), "aoa.geometry.p_AE")});
  const TdmSchedule& t = s.aoa.schedule;
  j["aoa"] = Json{{"geometry", {{"p_AE", elements}, {"reference_element", s.aoa.geometry.reference_element}}},
                  {"schedule",
                   {{"slot_samples", t.slot_samples},
                    {"settle_samples", t.settle_samples},
                    {"sequence", t.sequence},
                    {"reference_element", t.reference_element},
                    {"first_slot_start", t.first_slot_start}}},
                  {"X_RA", poseToJson(s.aoa.X_RA, "aoa.X_RA")},
                  {"rate_hz", finite(s.aoa.rate_hz, "aoa.rate_hz")},
                  {"sample_rate_hz", finite(s.aoa.sample_rate_hz, "aoa.sample_rate_hz")},
                  {"center_frequency_hz", finite(s.aoa.center_frequency_hz, "aoa.center_frequency_hz")},
                  {"carrier_frequency_hz", finite(s.aoa.carrier_frequency_hz, "aoa.carrier_frequency_hz")},
                  {"latency_ns", s.aoa.latency_ns}};
  j["footprint"] = Json{{"length_m", finite(s.footprint.length_m, "footprint.length_m")},
                        {"width_m", finite(s.footprint.width_m, "footprint.width_m")},
                        {"height_m", finite(s.footprint.height_m, "footprint.height_m")}};
  const BaseLimits& l = s.limits;
  j["limits"] = Json{{"max_vx_mps", finite(l.max_vx_mps, "limits.max_vx_mps")},
                     {"max_vy_mps", finite(l.max_vy_mps, "limits.max_vy_mps")},
                     {"max_yaw_rate_radps", finite(l.max_yaw_rate_radps, "limits.max_yaw_rate_radps")},
                     {"max_accel_mps2", finite(l.max_accel_mps2, "limits.max_accel_mps2")},
                     {"max_yaw_accel_radps2", finite(l.max_yaw_accel_radps2, "limits.max_yaw_accel_radps2")}};
  return j;
}

Json pose2ToJson(const Pose2& X, const std::string& ctx) {
  for (double v : {X.x, X.y, X.yaw})
    if (!std::isfinite(v))
      throw std::invalid_argument("EpisodeWriter: " + ctx + " is not finite; episode.json can hold finite numbers only");
  return Json{{"x_m", X.x}, {"y_m", X.y}, {"yaw_rad", X.yaw}};
}

Json infoToJson(const EpisodeInfo& info) {
  Json j{{"name", info.name},
         {"source", info.source},
         {"seed", info.seed},
         {"step_ns", info.step_ns},
         {"start_ns", info.start_ns}};
  if (info.spec) j["spec"] = *info.spec;
  return j;
}

// ---------------------------------------------------------------------------------------------
// JsonFields

void JsonFields::fail(const std::string& ctx, const std::string& what) const {
  if (ctx.empty()) throw InputError(path_ + ": " + what);
  throw InputError(path_ + ": field '" + ctx + "': " + what);
}

const Json& JsonFields::member(const Json& obj, const std::string& ctx, const char* key) const {
  const std::string name = ctx.empty() ? key : ctx + "." + key;
  if (!obj.is_object()) fail(ctx, "expected an object");
  const auto it = obj.find(key);
  if (it == obj.end()) fail(name, "missing");
  return *it;
}

const Json* JsonFields::optionalMember(const Json& obj, const char* key) const {
  if (!obj.is_object()) return nullptr;
  const auto it = obj.find(key);
  return it == obj.end() ? nullptr : &*it;
}

double JsonFields::number(const Json& v, const std::string& ctx) const {
  if (!v.is_number()) fail(ctx, "expected a number, got " + v.dump());
  return v.get<double>();
}

std::int64_t JsonFields::integer(const Json& v, const std::string& ctx) const {
  if (v.is_number_unsigned()) {
    const auto u = v.get<std::uint64_t>();
    if (u > static_cast<std::uint64_t>(INT64_MAX)) fail(ctx, "integer out of range: " + v.dump());
    return static_cast<std::int64_t>(u);
  }
  if (!v.is_number_integer()) fail(ctx, "expected an integer, got " + v.dump());
  return v.get<std::int64_t>();
}

std::uint64_t JsonFields::unsignedInteger(const Json& v, const std::string& ctx) const {
  if (!v.is_number_unsigned()) fail(ctx, "expected an unsigned integer, got " + v.dump());
  return v.get<std::uint64_t>();
}

bool JsonFields::boolean(const Json& v, const std::string& ctx) const {
  if (!v.is_boolean()) fail(ctx, "expected true or false, got " + v.dump());
  return v.get<bool>();
}

std::string JsonFields::string(const Json& v, const std::string& ctx) const {
  if (!v.is_string()) fail(ctx, "expected a string, got " + v.dump());
  return v.get<std::string>();
}

const Json& JsonFields::object(const Json& v, const std::string& ctx) const {
  if (!v.is_object()) fail(ctx, "expected an object");
  return v;
}

const Json& JsonFields::array(const Json& v, const std::string& ctx, std::size_t size) const {
  if (!v.is_array()) fail(ctx, "expected an array");
  if (size != SIZE_MAX && v.size() != size)
    fail(ctx, "expected " + std::to_string(size) + " entries, got " + std::to_string(v.size()));
  return v;
}

namespace {

int int32Field(const JsonFields& f, const Json& obj, const std::string& ctx, const char* key) {
  const std::int64_t v = f.integer(f.member(obj, ctx, key), ctx + "." + key);
  if (v < INT32_MIN || v > INT32_MAX) f.fail(ctx + "." + key, "integer out of range: " + std::to_string(v));
  return static_cast<int>(v);
}
double numberField(const JsonFields& f, const Json& obj, const std::string& ctx, const char* key) {
  return f.number(f.member(obj, ctx, key), ctx + "." + key);
}
std::int64_t int64Field(const JsonFields& f, const Json& obj, const std::string& ctx, const char* key) {
  return f.integer(f.member(obj, ctx, key), ctx + "." + key);
}
bool boolField(const JsonFields& f, const Json& obj, const std::string& ctx, const char* key) {
  return f.boolean(f.member(obj, ctx, key), ctx + "." + key);
}

}  // namespace

Pose2 pose2FromJson(const Json& j, const JsonFields& f, const std::string& ctx) {
  f.object(j, ctx);
  return Pose2{numberField(f, j, ctx, "x_m"), numberField(f, j, ctx, "y_m"), numberField(f, j, ctx, "yaw_rad")};
}

SensorSuite suiteFromJson(const Json& j, const JsonFields& f, std::int64_t format_version) {
  const std::string c = "sensors";
  f.object(j, c);
  SensorSuite s;
  s.odometry_rate_hz = numberField(f, j, c, "odometry_rate_hz");
  s.odometry_latency_ns = int64Field(f, j, c, "odometry_latency_ns");
  s.has_lidar = boolField(f, j, c, "has_lidar");
  {
    const std::string cl = c + ".lidar";
    const Json& l = f.object(f.member(j, c, "lidar"), cl);
    const std::string cm = cl + ".model";
    const Json& m = f.object(f.member(l, cl, "model"), cm);
    LidarDescription& d = s.lidar.model;
    d.num_rings = int32Field(f, m, cm, "num_rings");
    d.min_elevation_deg = numberField(f, m, cm, "min_elevation_deg");
    d.max_elevation_deg = numberField(f, m, cm, "max_elevation_deg");
    d.azimuth_step_deg = numberField(f, m, cm, "azimuth_step_deg");
    d.rate_hz = numberField(f, m, cm, "rate_hz");
    d.min_range_m = numberField(f, m, cm, "min_range_m");
    d.max_range_m = numberField(f, m, cm, "max_range_m");
    s.lidar.X_RL = poseFromJson(f.member(l, cl, "X_RL"), f, cl + ".X_RL");
    s.lidar.range_noise_std_m = numberField(f, l, cl, "range_noise_std_m");
    s.lidar.latency_ns = int64Field(f, l, cl, "latency_ns");
  }
  const Json& cams = f.array(f.member(j, c, "cameras"), c + ".cameras");
  for (std::size_t i = 0; i < cams.size(); ++i) {
    const std::string cc = c + ".cameras[" + std::to_string(i) + "]";
    const Json& cj = f.object(cams[i], cc);
    CameraInfo ci;
    ci.name = f.string(f.member(cj, cc, "name"), cc + ".name");
    const std::string ck = cc + ".intrinsics";
    const Json& kj = f.object(f.member(cj, cc, "intrinsics"), ck);
    ci.intrinsics.width = int32Field(f, kj, ck, "width");
    ci.intrinsics.height = int32Field(f, kj, ck, "height");
    ci.intrinsics.fx = numberField(f, kj, ck, "fx");
    ci.intrinsics.fy = numberField(f, kj, ck, "fy");
    ci.intrinsics.cx = numberField(f, kj, ck, "cx");
    ci.intrinsics.cy = numberField(f, kj, ck, "cy");
    ci.X_RC = poseFromJson(f.member(cj, cc, "X_RC"), f, cc + ".X_RC");
    ci.rate_hz = numberField(f, cj, cc, "rate_hz");
    ci.min_range_m = numberField(f, cj, cc, "min_range_m");
    ci.max_range_m = numberField(f, cj, cc, "max_range_m");
    ci.latency_ns = int64Field(f, cj, cc, "latency_ns");
    ci.has_detector = boolField(f, cj, cc, "has_detector");
    ci.detector_latency_ns = int64Field(f, cj, cc, "detector_latency_ns");
    s.cameras.push_back(std::move(ci));
  }
  s.has_aoa = boolField(f, j, c, "has_aoa");
  {
    const std::string ca = c + ".aoa";
    const Json& a = f.object(f.member(j, c, "aoa"), ca);
    const std::string cg = ca + ".geometry";
    const Json& g = f.object(f.member(a, ca, "geometry"), cg);
    const Json& pts = f.array(f.member(g, cg, "p_AE"), cg + ".p_AE");
    s.aoa.geometry.p_AE.clear();
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const std::string cp = cg + ".p_AE[" + std::to_string(i) + "]";
      const Json& p = f.array(pts[i], cp, 3);
      s.aoa.geometry.p_AE.emplace_back(f.number(p[0], cp), f.number(p[1], cp), f.number(p[2], cp));
    }
    s.aoa.geometry.reference_element = int32Field(f, g, cg, "reference_element");
    const std::string cs = ca + ".schedule";
    const Json& t = f.object(f.member(a, ca, "schedule"), cs);
    TdmSchedule& sc = s.aoa.schedule;
    sc.slot_samples = int32Field(f, t, cs, "slot_samples");
    sc.settle_samples = int32Field(f, t, cs, "settle_samples");
    const Json& seq = f.array(f.member(t, cs, "sequence"), cs + ".sequence");
    sc.sequence.clear();
    for (const Json& e : seq) {
      const std::int64_t v = f.integer(e, cs + ".sequence");
      if (v < INT32_MIN || v > INT32_MAX) f.fail(cs + ".sequence", "integer out of range: " + std::to_string(v));
      sc.sequence.push_back(static_cast<int>(v));
    }
    sc.reference_element = int32Field(f, t, cs, "reference_element");
    sc.first_slot_start = int64Field(f, t, cs, "first_slot_start");
    s.aoa.X_RA = poseFromJson(f.member(a, ca, "X_RA"), f, ca + ".X_RA");
    s.aoa.rate_hz = numberField(f, a, ca, "rate_hz");
    s.aoa.sample_rate_hz = numberField(f, a, ca, "sample_rate_hz");
    s.aoa.center_frequency_hz = numberField(f, a, ca, "center_frequency_hz");
    s.aoa.carrier_frequency_hz = numberField(f, a, ca, "carrier_frequency_hz");
    s.aoa.latency_ns = int64Field(f, a, ca, "latency_ns");
  }
  {
    const std::string cf = c + ".footprint";
    const Json& fp = f.object(f.member(j, c, "footprint"), cf);
    s.footprint.length_m = numberField(f, fp, cf, "length_m");
    s.footprint.width_m = numberField(f, fp, cf, "width_m");
    s.footprint.height_m = numberField(f, fp, cf, "height_m");
  }
  if (format_version >= 2) {
    const std::string cl = c + ".limits";
    const Json& l = f.object(f.member(j, c, "limits"), cl);
    BaseLimits& b = s.limits;
    for (auto [key, value] : {std::pair<const char*, double*>{"max_vx_mps", &b.max_vx_mps},
                              {"max_vy_mps", &b.max_vy_mps},
                              {"max_yaw_rate_radps", &b.max_yaw_rate_radps},
                              {"max_accel_mps2", &b.max_accel_mps2},
                              {"max_yaw_accel_radps2", &b.max_yaw_accel_radps2}}) {
      *value = numberField(f, l, cl, key);
      if (!(*value >= 0)) {
        std::string got;
        appendDouble(got, *value);
        f.fail(cl + "." + key, "expected a number >= 0, got " + got);
      }
    }
  }
  return s;
}

EpisodeInfo infoFromJson(const Json& j, const JsonFields& f) {
  const std::string c = "info";
  f.object(j, c);
  EpisodeInfo info;
  info.name = f.string(f.member(j, c, "name"), c + ".name");
  info.source = f.string(f.member(j, c, "source"), c + ".source");
  info.seed = f.unsignedInteger(f.member(j, c, "seed"), c + ".seed");
  info.step_ns = int64Field(f, j, c, "step_ns");
  if (info.step_ns <= 0) f.fail(c + ".step_ns", "expected an integer > 0, got " + std::to_string(info.step_ns));
  info.start_ns = int64Field(f, j, c, "start_ns");
  if (const Json* spec = f.optionalMember(j, "spec")) info.spec = f.string(*spec, c + ".spec");
  return info;
}

}  // namespace leash::recorded::internal

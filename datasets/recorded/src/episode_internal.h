#pragma once
// Internal pieces shared by the episode writer and reader (EPISODE_FORMAT.md): file names, CSV
// headers, exact number formatting, the PCD layout and the SensorSuite <-> JSON mapping. Not
// installed; not part of the public API.

#include <cstdint>
#include <cstdio>
#include <string>

#include <nlohmann/json.hpp>

#include "leash/core/messages.h"
#include "leash/recorded/episode.h"

namespace leash::recorded::internal {

using Json = nlohmann::json;

inline constexpr const char* kEpisodeFormatName = "leash_episode";
inline constexpr const char* kEpisodeJson = "episode.json";
inline constexpr const char* kStepsCsv = "steps.csv";
inline constexpr const char* kOdometryCsv = "odometry.csv";
inline constexpr const char* kLidarCsv = "lidar.csv";
inline constexpr const char* kLidarDir = "lidar";
inline constexpr const char* kDepthCsv = "depth.csv";
inline constexpr const char* kDepthDir = "depth";
inline constexpr const char* kDetectionsJsonl = "detections.jsonl";
inline constexpr const char* kAoaCsv = "aoa.csv";
inline constexpr const char* kAoaSigmfBase = "aoa";
inline constexpr const char* kTruthCsv = "truth.csv";
inline constexpr const char* kTruthPeopleCsv = "truth_people.csv";

inline constexpr const char* kStepsHeader =
    "step,t_ns,vx_mps,vy_mps,yaw_rate_radps,odometry,lidar,depth,detections,aoa";
inline constexpr const char* kOdometryHeader = "step,t_ns,x_m,y_m,yaw_rad,vx_mps,vy_mps,yaw_rate_radps";
inline constexpr const char* kLidarHeader = "scan,step,t_ns,num_rings,azimuth_steps,file";
inline constexpr const char* kDepthHeader = "step,t_ns,camera,width,height,offset_bytes";
inline constexpr const char* kAoaHeader = "cycle,step,t_ns,sample_rate_hz,center_frequency_hz,first_sample";
inline constexpr const char* kTruthHeader =
    "step,t_ns,x_m,y_m,yaw_rad,vx_mps,vy_mps,yaw_rate_radps,leader_id,beacon_x_m,beacon_y_m,beacon_z_m,"
    "clearance_static_m,clearance_people_m,collision_static,collision_people,people";
inline constexpr const char* kTruthPeopleHeader = "step,id,x_m,y_m,vx_mps,vy_mps,radius_m,height_m,is_leader";

/// Every file and folder name of the format (what an overwrite deletes).
inline const char* const kEpisodeEntries[] = {
    kEpisodeJson, "episode.json.tmp", kStepsCsv,    kOdometryCsv,      kLidarCsv,          kLidarDir,
    kDepthCsv,    kDepthDir,          kDetectionsJsonl, kAoaCsv,       "aoa.sigmf-meta",   "aoa.sigmf-data",
    kTruthCsv,    kTruthPeopleCsv};

/// Bytes of one PCD point record: x y z range azimuth (float32), ring (uint16), valid (uint8), hit_id (int32).
inline constexpr std::size_t kPcdPointBytes = 27;

/// The exact PCD header the writer produces for a scan of `width` x `height` points.
inline std::string pcdHeader(int width, int height) {
  return "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS x y z range azimuth ring valid hit_id\n"
         "SIZE 4 4 4 4 4 2 1 4\nTYPE F F F F F U U I\nCOUNT 1 1 1 1 1 1 1 1\nWIDTH " +
         std::to_string(width) + "\nHEIGHT " + std::to_string(height) + "\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " +
         std::to_string(static_cast<std::int64_t>(width) * height) + "\nDATA binary\n";
}

/// The PCD file name of scan `index`, relative to the episode folder ("lidar/scan_000042.pcd").
inline std::string pcdName(std::int64_t index) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "lidar/scan_%06lld.pcd", static_cast<long long>(index));
  return buf;
}

/// The depth file of camera `camera`, relative to the episode folder ("depth/camera_0.f32").
inline std::string depthName(int camera) { return "depth/camera_" + std::to_string(camera) + ".f32"; }

/// Appends a double with 17 significant digits (reads back bit-identical), "inf"/"-inf"/"nan" if non-finite.
void appendDouble(std::string& out, double v);
/// Appends a float with 9 significant digits (reads back bit-identical through strtof).
void appendFloat(std::string& out, float v);
/// Appends a decimal integer.
void appendInt(std::string& out, std::int64_t v);

/// SensorSuite -> JSON. Throws std::invalid_argument naming the field if a number is not finite.
Json suiteToJson(const SensorSuite& suite);
/// EpisodeInfo -> JSON.
Json infoToJson(const EpisodeInfo& info);

/// Reads typed fields out of JSON; every failure is an InputError "PATH: field 'a.b.c': what".
class JsonFields {
 public:
  explicit JsonFields(std::string path) : path_(std::move(path)) {}
  const Json& member(const Json& obj, const std::string& ctx, const char* key) const;
  const Json* optionalMember(const Json& obj, const char* key) const;
  double number(const Json& v, const std::string& ctx) const;
  std::int64_t integer(const Json& v, const std::string& ctx) const;
  std::uint64_t unsignedInteger(const Json& v, const std::string& ctx) const;
  bool boolean(const Json& v, const std::string& ctx) const;
  std::string string(const Json& v, const std::string& ctx) const;
  const Json& object(const Json& v, const std::string& ctx) const;
  const Json& array(const Json& v, const std::string& ctx, std::size_t size = SIZE_MAX) const;
  [[noreturn]] void fail(const std::string& ctx, const std::string& what) const;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

/// JSON -> SensorSuite (InputError through `f`, fields named from "sensors"). `format_version` 1 has
/// no `limits` (read as all 0, unknown); from 2 on they are required.
SensorSuite suiteFromJson(const Json& j, const JsonFields& f, std::int64_t format_version);
/// Pose2 -> JSON {"x_m", "y_m", "yaw_rad"} (throws std::invalid_argument on a non-finite number).
Json pose2ToJson(const Pose2& X, const std::string& ctx);
/// JSON {"x_m", "y_m", "yaw_rad"} -> Pose2 (InputError through `f`, fields named from `ctx`).
Pose2 pose2FromJson(const Json& j, const JsonFields& f, const std::string& ctx);
/// JSON -> EpisodeInfo (InputError through `f`, fields named from "info").
EpisodeInfo infoFromJson(const Json& j, const JsonFields& f);

}  // namespace leash::recorded::internal

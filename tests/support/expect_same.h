#pragma once
/// @file expect_same.h
/// Test support: bit-exact gtest comparisons of the message types of leash/core/messages.h
/// (SensorSuite, SensorFrame, GroundTruth), shared by the episode round-trip tests and the scene
/// record -> replay tests. Doubles and floats compare by their bits (so NaN equals NaN, -0 differs
/// from +0).
#include <cstring>

#include <gtest/gtest.h>

#include "leash/core/messages.h"

namespace leash::testing {

/// True if a and b have the same object representation.
template <class T>
bool sameBits(const T& a, const T& b) {
  return std::memcmp(&a, &b, sizeof(T)) == 0;
}
#define EXPECT_BITS(a, b) EXPECT_TRUE(::leash::testing::sameBits(a, b)) << #a << " = " << (a) << " vs " << (b)

inline void expectPose3(const Pose3& a, const Pose3& b) {
  for (int i = 0; i < 9; ++i) EXPECT_BITS(a.R(i / 3, i % 3), b.R(i / 3, i % 3));
  for (int i = 0; i < 3; ++i) EXPECT_BITS(a.p(i), b.p(i));
}

inline void expectSuite(const SensorSuite& a, const SensorSuite& b) {
  EXPECT_BITS(a.odometry_rate_hz, b.odometry_rate_hz);
  EXPECT_EQ(a.odometry_latency_ns, b.odometry_latency_ns);
  EXPECT_EQ(a.has_lidar, b.has_lidar);
  EXPECT_EQ(a.lidar.model.num_rings, b.lidar.model.num_rings);
  EXPECT_BITS(a.lidar.model.min_elevation_deg, b.lidar.model.min_elevation_deg);
  EXPECT_BITS(a.lidar.model.max_elevation_deg, b.lidar.model.max_elevation_deg);
  EXPECT_BITS(a.lidar.model.azimuth_step_deg, b.lidar.model.azimuth_step_deg);
  EXPECT_BITS(a.lidar.model.rate_hz, b.lidar.model.rate_hz);
  EXPECT_BITS(a.lidar.model.min_range_m, b.lidar.model.min_range_m);
  EXPECT_BITS(a.lidar.model.max_range_m, b.lidar.model.max_range_m);
  expectPose3(a.lidar.X_RL, b.lidar.X_RL);
  EXPECT_BITS(a.lidar.range_noise_std_m, b.lidar.range_noise_std_m);
  EXPECT_EQ(a.lidar.latency_ns, b.lidar.latency_ns);
  ASSERT_EQ(a.cameras.size(), b.cameras.size());
  for (std::size_t i = 0; i < a.cameras.size(); ++i) {
    const CameraInfo& x = a.cameras[i];
    const CameraInfo& y = b.cameras[i];
    EXPECT_EQ(x.name, y.name);
    EXPECT_EQ(x.intrinsics.width, y.intrinsics.width);
    EXPECT_EQ(x.intrinsics.height, y.intrinsics.height);
    EXPECT_BITS(x.intrinsics.fx, y.intrinsics.fx);
    EXPECT_BITS(x.intrinsics.fy, y.intrinsics.fy);
    EXPECT_BITS(x.intrinsics.cx, y.intrinsics.cx);
    EXPECT_BITS(x.intrinsics.cy, y.intrinsics.cy);
    expectPose3(x.X_RC, y.X_RC);
    EXPECT_BITS(x.rate_hz, y.rate_hz);
    EXPECT_BITS(x.min_range_m, y.min_range_m);
    EXPECT_BITS(x.max_range_m, y.max_range_m);
    EXPECT_EQ(x.latency_ns, y.latency_ns);
    EXPECT_EQ(x.has_detector, y.has_detector);
    EXPECT_EQ(x.detector_latency_ns, y.detector_latency_ns);
  }
  EXPECT_EQ(a.has_aoa, b.has_aoa);
  ASSERT_EQ(a.aoa.geometry.p_AE.size(), b.aoa.geometry.p_AE.size());
  for (std::size_t i = 0; i < a.aoa.geometry.p_AE.size(); ++i)
    for (int c = 0; c < 3; ++c) EXPECT_BITS(a.aoa.geometry.p_AE[i](c), b.aoa.geometry.p_AE[i](c));
  EXPECT_EQ(a.aoa.geometry.reference_element, b.aoa.geometry.reference_element);
  EXPECT_EQ(a.aoa.schedule.slot_samples, b.aoa.schedule.slot_samples);
  EXPECT_EQ(a.aoa.schedule.settle_samples, b.aoa.schedule.settle_samples);
  EXPECT_EQ(a.aoa.schedule.sequence, b.aoa.schedule.sequence);
  EXPECT_EQ(a.aoa.schedule.reference_element, b.aoa.schedule.reference_element);
  EXPECT_EQ(a.aoa.schedule.first_slot_start, b.aoa.schedule.first_slot_start);
  expectPose3(a.aoa.X_RA, b.aoa.X_RA);
  EXPECT_BITS(a.aoa.rate_hz, b.aoa.rate_hz);
  EXPECT_BITS(a.aoa.sample_rate_hz, b.aoa.sample_rate_hz);
  EXPECT_BITS(a.aoa.center_frequency_hz, b.aoa.center_frequency_hz);
  EXPECT_BITS(a.aoa.carrier_frequency_hz, b.aoa.carrier_frequency_hz);
  EXPECT_EQ(a.aoa.latency_ns, b.aoa.latency_ns);
  EXPECT_BITS(a.footprint.length_m, b.footprint.length_m);
  EXPECT_BITS(a.footprint.width_m, b.footprint.width_m);
  EXPECT_BITS(a.footprint.height_m, b.footprint.height_m);
  EXPECT_BITS(a.limits.max_vx_mps, b.limits.max_vx_mps);
  EXPECT_BITS(a.limits.max_vy_mps, b.limits.max_vy_mps);
  EXPECT_BITS(a.limits.max_yaw_rate_radps, b.limits.max_yaw_rate_radps);
  EXPECT_BITS(a.limits.max_accel_mps2, b.limits.max_accel_mps2);
  EXPECT_BITS(a.limits.max_yaw_accel_radps2, b.limits.max_yaw_accel_radps2);
}

inline void expectFrame(const SensorFrame& a, const SensorFrame& b) {
  EXPECT_EQ(a.t_ns, b.t_ns);
  ASSERT_EQ(a.odometry.size(), b.odometry.size());
  for (std::size_t i = 0; i < a.odometry.size(); ++i) {
    const Odometry& x = a.odometry[i];
    const Odometry& y = b.odometry[i];
    EXPECT_EQ(x.t_ns, y.t_ns);
    EXPECT_BITS(x.X_OR.x, y.X_OR.x);
    EXPECT_BITS(x.X_OR.y, y.X_OR.y);
    EXPECT_BITS(x.X_OR.yaw, y.X_OR.yaw);
    EXPECT_BITS(x.vx_mps, y.vx_mps);
    EXPECT_BITS(x.vy_mps, y.vy_mps);
    EXPECT_BITS(x.yaw_rate_radps, y.yaw_rate_radps);
  }
  ASSERT_EQ(a.lidar.size(), b.lidar.size());
  for (std::size_t i = 0; i < a.lidar.size(); ++i) {
    const LidarScan& x = a.lidar[i];
    const LidarScan& y = b.lidar[i];
    EXPECT_EQ(x.t_ns, y.t_ns);
    EXPECT_EQ(x.num_rings, y.num_rings);
    EXPECT_EQ(x.azimuth_steps, y.azimuth_steps);
    ASSERT_EQ(x.points.size(), y.points.size());
    for (std::size_t p = 0; p < x.points.size(); ++p) {
      const LidarPoint& u = x.points[p];
      const LidarPoint& v = y.points[p];
      EXPECT_BITS(u.x, v.x);
      EXPECT_BITS(u.y, v.y);
      EXPECT_BITS(u.z, v.z);
      EXPECT_BITS(u.range_m, v.range_m);
      EXPECT_BITS(u.azimuth_rad, v.azimuth_rad);
      EXPECT_EQ(u.ring, v.ring);
      EXPECT_EQ(u.valid, v.valid);
      EXPECT_EQ(u.hit_id, v.hit_id);
    }
  }
  ASSERT_EQ(a.depth.size(), b.depth.size());
  for (std::size_t i = 0; i < a.depth.size(); ++i) {
    EXPECT_EQ(a.depth[i].camera, b.depth[i].camera);
    EXPECT_EQ(a.depth[i].image.t_ns, b.depth[i].image.t_ns);
    EXPECT_EQ(a.depth[i].image.width, b.depth[i].image.width);
    EXPECT_EQ(a.depth[i].image.height, b.depth[i].image.height);
    ASSERT_EQ(a.depth[i].image.depth_m.size(), b.depth[i].image.depth_m.size());
    EXPECT_EQ(0, std::memcmp(a.depth[i].image.depth_m.data(), b.depth[i].image.depth_m.data(),
                             a.depth[i].image.depth_m.size() * sizeof(float)));
  }
  ASSERT_EQ(a.detections.size(), b.detections.size());
  for (std::size_t i = 0; i < a.detections.size(); ++i) {
    const DetectionFrame& x = a.detections[i];
    const DetectionFrame& y = b.detections[i];
    EXPECT_EQ(x.t_ns, y.t_ns);
    EXPECT_EQ(x.camera, y.camera);
    ASSERT_EQ(x.detections.size(), y.detections.size());
    for (std::size_t d = 0; d < x.detections.size(); ++d) {
      EXPECT_BITS(x.detections[d].u_min, y.detections[d].u_min);
      EXPECT_BITS(x.detections[d].v_min, y.detections[d].v_min);
      EXPECT_BITS(x.detections[d].u_max, y.detections[d].u_max);
      EXPECT_BITS(x.detections[d].v_max, y.detections[d].v_max);
      EXPECT_BITS(x.detections[d].score, y.detections[d].score);
      EXPECT_EQ(x.detections[d].class_id, y.detections[d].class_id);
      EXPECT_EQ(x.detections[d].truth_id, y.detections[d].truth_id);
    }
  }
  ASSERT_EQ(a.aoa.size(), b.aoa.size());
  for (std::size_t i = 0; i < a.aoa.size(); ++i) {
    EXPECT_EQ(a.aoa[i].t_ns, b.aoa[i].t_ns);
    EXPECT_BITS(a.aoa[i].sample_rate_hz, b.aoa[i].sample_rate_hz);
    EXPECT_BITS(a.aoa[i].center_frequency_hz, b.aoa[i].center_frequency_hz);
    ASSERT_EQ(a.aoa[i].ch0.size(), b.aoa[i].ch0.size());
    ASSERT_EQ(a.aoa[i].ch1.size(), b.aoa[i].ch1.size());
    EXPECT_EQ(0, std::memcmp(a.aoa[i].ch0.data(), b.aoa[i].ch0.data(), a.aoa[i].ch0.size() * 8));
    EXPECT_EQ(0, std::memcmp(a.aoa[i].ch1.data(), b.aoa[i].ch1.data(), a.aoa[i].ch1.size() * 8));
  }
}

inline void expectTruth(const GroundTruth& a, const GroundTruth& b) {
  EXPECT_EQ(a.t_ns, b.t_ns);
  EXPECT_BITS(a.X_WR.x, b.X_WR.x);
  EXPECT_BITS(a.X_WR.y, b.X_WR.y);
  EXPECT_BITS(a.X_WR.yaw, b.X_WR.yaw);
  EXPECT_BITS(a.X_WO.x, b.X_WO.x);
  EXPECT_BITS(a.X_WO.y, b.X_WO.y);
  EXPECT_BITS(a.X_WO.yaw, b.X_WO.yaw);
  EXPECT_BITS(a.v_R.vx_mps, b.v_R.vx_mps);
  EXPECT_BITS(a.v_R.vy_mps, b.v_R.vy_mps);
  EXPECT_BITS(a.v_R.yaw_rate_radps, b.v_R.yaw_rate_radps);
  EXPECT_EQ(a.leader_id, b.leader_id);
  for (int i = 0; i < 3; ++i) EXPECT_BITS(a.p_W_beacon(i), b.p_W_beacon(i));
  EXPECT_BITS(a.clearance_static_m, b.clearance_static_m);
  EXPECT_BITS(a.clearance_people_m, b.clearance_people_m);
  EXPECT_EQ(a.collision_static, b.collision_static);
  EXPECT_EQ(a.collision_people, b.collision_people);
  ASSERT_EQ(a.people.size(), b.people.size());
  for (std::size_t i = 0; i < a.people.size(); ++i) {
    const PersonTruth& x = a.people[i];
    const PersonTruth& y = b.people[i];
    EXPECT_EQ(x.id, y.id);
    for (int c = 0; c < 2; ++c) {
      EXPECT_BITS(x.p_W(c), y.p_W(c));
      EXPECT_BITS(x.v_W(c), y.v_W(c));
    }
    EXPECT_BITS(x.radius_m, y.radius_m);
    EXPECT_BITS(x.height_m, y.height_m);
    EXPECT_EQ(x.is_leader, y.is_leader);
  }
}

}  // namespace leash::testing

// Tests of the SigMF AoA recording format: writer -> reader round trips (cf32_le, ci16_le), a
// recording written byte by byte "by a different program", every bad-input error with its exact
// message, and robustness against truncated and garbage files.

#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "leash/core/angles.h"
#include "leash/core/error.h"
#include "leash/core/rng.h"
#include "leash/recorded/sigmf.h"

namespace leash::recorded {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

class SigmfTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("leash_test_recorded_" + std::to_string(::getpid()) + "_" + info->test_suite_name() + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string base(const std::string& name) const { return (dir_ / name).string(); }

  static void writeText(const std::string& path, const std::string& text) {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out << text;
  }
  static void writeBytes(const std::string& path, const std::vector<unsigned char>& bytes) {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  }

  fs::path dir_;
};

// ------------------------------------------------------------------------------------------------
// Round trips

AoaRecordingInfo makeHeader(SigmfDatatype datatype) {
  AoaRecordingInfo h;
  h.datatype = datatype;
  h.sample_rate_hz = 1e6;
  h.schedule.slot_samples = 64;
  h.schedule.settle_samples = 8;
  h.schedule.sequence = {0, 1, 2, 3, 4, 5, 6, 7};
  h.schedule.reference_element = 8;
  h.schedule.first_slot_start = 5;
  h.geometry = ArrayGeometry::uniformCircular(8, 0.0817);
  h.cycle_interval_s = 0.2;  // 5 Hz: one cycle of 512 us recorded per 200 ms
  h.description = "round trip";
  h.author = "test";
  h.hw = "B210 + 8:1 switch";
  return h;
}

/// A deterministic cycle with values well inside [-1, 1].
AoaCycle makeCycle(int k, int samples, double rate_hz, double freq_hz) {
  AoaCycle c;
  c.sample_rate_hz = rate_hz;
  c.center_frequency_hz = freq_hz;
  c.ch0.resize(samples);
  c.ch1.resize(samples);
  for (int i = 0; i < samples; ++i) {
    const double ph = 0.01 * i + 0.7 * k;
    c.ch0[i] = {static_cast<float>(0.8 * std::cos(ph)), static_cast<float>(0.8 * std::sin(ph))};
    c.ch1[i] = {static_cast<float>(0.5 * std::cos(-ph + 0.3)), static_cast<float>(0.5 * std::sin(-ph + 0.3))};
  }
  return c;
}

void expectRoundTrip(SigmfDatatype datatype, const std::string& name, float tolerance) {
  const AoaRecordingInfo h = makeHeader(datatype);
  const int cs = h.schedule.cycleSamples();
  const double f = 2.44e9;
  std::vector<AoaCycle> written;
  {
    SigmfAoaWriter w(name + ".sigmf-meta", h);
    // A 3-sample lead-in before first_slot_start = 5: the writer pads 2 zeros before cycle 0.
    const std::vector<std::complex<float>> lead(3, {0.25f, -0.25f});
    w.writeSamples(lead.data(), lead.data(), lead.size());
    w.beginCapture(f, deg2rad(30.0), deg2rad(5.0), "2026-12-13T19:00:00.000Z");
    for (int k = 0; k < 3; ++k) {
      written.push_back(makeCycle(k, cs, h.sample_rate_hz, f));
      w.writeCycle(written.back());
    }
    w.beginCapture(f, deg2rad(-120.0), std::nullopt);
    for (int k = 3; k < 5; ++k) {
      written.push_back(makeCycle(k, cs, h.sample_rate_hz, f));
      w.writeCycle(written.back());
    }
    // A trailing partial cycle is kept in the file but is not a cycle.
    const std::vector<std::complex<float>> tail(100, {0.1f, 0.1f});
    w.writeSamples(tail.data(), tail.data(), tail.size());
    EXPECT_EQ(w.samplesWritten(), 5 + 5 * cs + 100);
    w.finish();
  }

  const SigmfAoaReader r(name + ".sigmf-meta");
  const AoaRecordingInfo& info = r.info();
  EXPECT_EQ(info.datatype, datatype);
  EXPECT_EQ(info.sample_rate_hz, 1e6);
  EXPECT_EQ(info.schedule.slot_samples, 64);
  EXPECT_EQ(info.schedule.settle_samples, 8);
  EXPECT_EQ(info.schedule.sequence, h.schedule.sequence);
  EXPECT_EQ(info.schedule.reference_element, 8);
  EXPECT_EQ(info.schedule.first_slot_start, 5);
  EXPECT_EQ(info.cycle_interval_s, 0.2);
  EXPECT_EQ(info.description, "round trip");
  EXPECT_EQ(info.author, "test");
  EXPECT_EQ(info.hw, "B210 + 8:1 switch");
  EXPECT_EQ(info.num_samples, 5 + 5 * cs + 100);
  ASSERT_EQ(info.geometry.p_AE.size(), 9u);
  EXPECT_EQ(info.geometry.reference_element, 8);
  for (int e = 0; e < 9; ++e) EXPECT_TRUE(info.geometry.p_AE[e].isApprox(h.geometry.p_AE[e], 1e-15) ||
                                          (info.geometry.p_AE[e] - h.geometry.p_AE[e]).norm() < 1e-15) << e;

  ASSERT_EQ(info.captures.size(), 2u);
  EXPECT_EQ(info.captures[0].sample_start, 3);  // where beginCapture was called, after the lead-in
  EXPECT_EQ(info.captures[1].sample_start, 5 + 3 * cs);
  EXPECT_EQ(info.captures[0].frequency_hz, f);
  EXPECT_NEAR(*info.captures[0].bearing_rad, deg2rad(30.0), 1e-12);
  EXPECT_NEAR(*info.captures[0].elevation_rad, deg2rad(5.0), 1e-12);
  EXPECT_EQ(info.captures[0].datetime, "2026-12-13T19:00:00.000Z");
  EXPECT_NEAR(*info.captures[1].bearing_rad, deg2rad(-120.0), 1e-12);
  EXPECT_FALSE(info.captures[1].elevation_rad.has_value());
  EXPECT_EQ(info.captures[1].element_geometry.size(), 9u);

  ASSERT_EQ(r.cycles().size(), 5u);
  for (int k = 0; k < 5; ++k) {
    const auto& c = r.cycles()[k];
    EXPECT_EQ(c.first_sample, 5 + k * cs) << k;
    EXPECT_EQ(c.capture, k < 3 ? 0 : 1) << k;
    EXPECT_EQ(c.t_ns, secondsToNs(5 / 1e6 + 0.2 * k)) << k;
    AoaCycle out;
    r.readCycle(k, out);
    EXPECT_EQ(out.t_ns, c.t_ns);
    EXPECT_EQ(out.sample_rate_hz, 1e6);
    EXPECT_EQ(out.center_frequency_hz, f);
    ASSERT_EQ(out.ch0.size(), static_cast<std::size_t>(cs));
    ASSERT_EQ(out.ch1.size(), static_cast<std::size_t>(cs));
    float max_err = 0;
    for (int i = 0; i < cs; ++i) {
      max_err = std::max(max_err, std::abs(out.ch0[i] - written[k].ch0[i]));
      max_err = std::max(max_err, std::abs(out.ch1[i] - written[k].ch1[i]));
    }
    EXPECT_LE(max_err, tolerance) << k;
  }
  AoaCycle out;
  EXPECT_THROW(r.readCycle(5, out), std::out_of_range);

  // The metadata itself: SigMF's clockwise azimuth (leash +30 deg CCW -> 330 deg), declared extensions.
  std::ifstream in(name + ".sigmf-meta");
  const Json meta = Json::parse(in);
  EXPECT_EQ(meta["global"]["core:version"], "1.2.0");
  EXPECT_EQ(meta["global"]["core:num_channels"], 2);
  EXPECT_EQ(meta["global"]["spatial:num_elements"], 9);
  EXPECT_EQ(meta["global"]["spatial:channel_index"], 0);
  EXPECT_EQ(meta["global"]["core:extensions"][1]["name"], "leash_tdm");
  EXPECT_EQ(meta["global"]["core:extensions"][1]["optional"], false);
  EXPECT_NEAR(meta["captures"][0]["spatial:emitter_bearing"]["azimuth"].get<double>(), 330.0, 1e-9);
  EXPECT_NEAR(meta["captures"][0]["spatial:emitter_bearing"]["elevation"].get<double>(), 5.0, 1e-9);
  EXPECT_NEAR(meta["captures"][1]["spatial:emitter_bearing"]["azimuth"].get<double>(), 120.0, 1e-9);
  EXPECT_NEAR(meta["captures"][0]["spatial:element_geometry"][2]["point"][1].get<double>(), 0.0817, 1e-15);
  EXPECT_TRUE(meta["annotations"].is_array());
  EXPECT_FALSE(fs::exists(name + ".sigmf-meta.tmp"));
}

TEST_F(SigmfTest, RoundTripCf32IsExact) { expectRoundTrip(SigmfDatatype::kCf32Le, base("rt_cf32"), 0.0f); }

TEST_F(SigmfTest, RoundTripCi16IsWithinQuantisation) {
  // Half a count of 1/32767 per component, for |re| and |im| together sqrt(2) times that, plus float rounding.
  expectRoundTrip(SigmfDatatype::kCi16Le, base("rt_ci16"), static_cast<float>(std::sqrt(2.0) * 0.5 / 32767 + 1e-6));
}

TEST_F(SigmfTest, Ci16SaturatesAndMapsNanToZero) {
  AoaRecordingInfo h = makeHeader(SigmfDatatype::kCi16Le);
  h.schedule.first_slot_start = 0;
  h.cycle_interval_s = 0;
  const int cs = h.schedule.cycleSamples();
  AoaCycle c = makeCycle(0, cs, h.sample_rate_hz, 2.4e9);
  c.ch0[0] = {2.0f, -3.0f};
  c.ch0[1] = {std::numeric_limits<float>::quiet_NaN(), 1.0f};
  c.ch1[0] = {-1.0f, 1.75f / 32767.0f};  // 1.75 counts rounds to 2
  {
    SigmfAoaWriter w(base("sat"), h);
    w.beginCapture(2.4e9, std::nullopt, std::nullopt);
    w.writeCycle(c);
  }  // the destructor finishes
  const SigmfAoaReader r(base("sat"));
  ASSERT_EQ(r.cycles().size(), 1u);
  EXPECT_EQ(r.cycles()[0].t_ns, 0);
  AoaCycle out;
  r.readCycle(0, out);
  EXPECT_EQ(out.ch0[0], std::complex<float>(1.0f, -32768.0f / 32767.0f));
  EXPECT_EQ(out.ch0[1], std::complex<float>(0.0f, 1.0f));
  EXPECT_FLOAT_EQ(out.ch1[0].real(), -1.0f);
  EXPECT_FLOAT_EQ(out.ch1[0].imag(), 2.0f / 32767.0f);
}

TEST_F(SigmfTest, CyclesStraddlingACaptureBoundaryAreSkipped) {
  AoaRecordingInfo h = makeHeader(SigmfDatatype::kCf32Le);
  h.cycle_interval_s = 0;  // contiguous: t = first_sample / rate
  const int cs = h.schedule.cycleSamples();
  {
    SigmfAoaWriter w(base("straddle"), h);
    w.beginCapture(2.44e9, deg2rad(10.0), std::nullopt);
    w.writeCycle(makeCycle(0, cs, h.sample_rate_hz, 2.44e9));  // grid k = 0 (after 5 zeros)
    const std::vector<std::complex<float>> half(cs / 2, {0.3f, 0.3f});
    w.writeSamples(half.data(), half.data(), half.size());
    w.beginCapture(2.44e9, deg2rad(20.0), std::nullopt);     // inside grid cycle k = 1
    w.writeCycle(makeCycle(2, cs, h.sample_rate_hz, 2.44e9));  // padded to grid k = 2
    // A frequency change starts a new capture that keeps the ground truth.
    w.writeCycle(makeCycle(3, cs, h.sample_rate_hz, 2.45e9));
    w.finish();
  }
  const SigmfAoaReader r(base("straddle"));
  ASSERT_EQ(r.info().captures.size(), 3u);
  EXPECT_EQ(r.info().captures[1].sample_start, 5 + cs + cs / 2);
  EXPECT_EQ(r.info().captures[2].sample_start, 5 + 3 * cs);
  EXPECT_EQ(r.info().captures[2].frequency_hz, 2.45e9);
  EXPECT_NEAR(*r.info().captures[2].bearing_rad, deg2rad(20.0), 1e-12);
  ASSERT_EQ(r.cycles().size(), 3u);
  EXPECT_EQ(r.cycles()[0].first_sample, 5);
  EXPECT_EQ(r.cycles()[1].first_sample, 5 + 2 * cs);
  EXPECT_EQ(r.cycles()[1].capture, 1);
  EXPECT_EQ(r.cycles()[1].t_ns, secondsToNs((5.0 + 2 * cs) / 1e6));
  EXPECT_EQ(r.cycles()[2].capture, 2);
  AoaCycle out;
  r.readCycle(1, out);
  const AoaCycle expected = makeCycle(2, cs, h.sample_rate_hz, 2.44e9);
  EXPECT_EQ(out.ch0, expected.ch0);
  EXPECT_EQ(out.ch1, expected.ch1);
  r.readCycle(2, out);
  EXPECT_EQ(out.center_frequency_hz, 2.45e9);
}

TEST_F(SigmfTest, WriterRejectsInconsistentInput) {
  AoaRecordingInfo h = makeHeader(SigmfDatatype::kCf32Le);
  h.sample_rate_hz = 0;
  try {
    SigmfAoaWriter w(base("bad"), h);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "SigmfAoaWriter: sample_rate_hz must be a finite number > 0, got 0.000000");
  }
  h = makeHeader(SigmfDatatype::kCf32Le);
  h.cycle_interval_s = 1e-4;  // shorter than the 512 us cycle
  EXPECT_THROW(SigmfAoaWriter(base("bad"), h), std::invalid_argument);
  h = makeHeader(SigmfDatatype::kCf32Le);
  SigmfAoaWriter w(base("bad"), h);
  EXPECT_THROW(w.writeCycle(makeCycle(0, 10, 1e6, 2.4e9)), std::invalid_argument);
  EXPECT_THROW(w.writeCycle(makeCycle(0, h.schedule.cycleSamples(), 2e6, 2.4e9)), std::invalid_argument);
  w.finish();
  EXPECT_THROW(w.writeCycle(makeCycle(0, h.schedule.cycleSamples(), 1e6, 2.4e9)), std::logic_error);
}

TEST(SigmfBearing, ConventionIsClockwiseAzimuthToCounterClockwiseBearing) {
  EXPECT_NEAR(bearingFromSigmfAzimuth(30.0), deg2rad(-30.0), 1e-15);
  EXPECT_NEAR(bearingFromSigmfAzimuth(90.0), deg2rad(-90.0), 1e-15);   // right of boresight
  EXPECT_NEAR(bearingFromSigmfAzimuth(270.0), deg2rad(90.0), 1e-15);   // left of boresight (+y)
  EXPECT_NEAR(bearingFromSigmfAzimuth(-45.0), deg2rad(45.0), 1e-15);
  EXPECT_NEAR(sigmfAzimuthFromBearing(deg2rad(90.0)), 270.0, 1e-12);
  EXPECT_NEAR(sigmfAzimuthFromBearing(deg2rad(-30.0)), 30.0, 1e-12);
  EXPECT_EQ(sigmfAzimuthFromBearing(0.0), 0.0);
  for (double az = 0; az < 360; az += 7.5) EXPECT_NEAR(sigmfAzimuthFromBearing(bearingFromSigmfAzimuth(az)), az, 1e-9);
}

// ------------------------------------------------------------------------------------------------
// A recording written by a different program: JSON text and data bytes built by hand.

/// IEEE-754 single-precision bit patterns of the values used below, little-endian bytes by hand.
void pushU32(std::vector<unsigned char>& b, std::uint32_t u) {
  b.push_back(static_cast<unsigned char>(u & 0xff));
  b.push_back(static_cast<unsigned char>((u >> 8) & 0xff));
  b.push_back(static_cast<unsigned char>((u >> 16) & 0xff));
  b.push_back(static_cast<unsigned char>((u >> 24) & 0xff));
}
std::uint32_t floatBits(float f) {
  std::uint32_t u;
  std::memcpy(&u, &f, 4);
  return u;
}

/// Metadata as another recorder would write it: 9-element UCA (element 0 on +X, element 2 on +Y),
/// the beacon at SigMF azimuth 30 deg (clockwise, i.e. to the right of boresight), 10 deg up,
/// schedule of 8 slots x 2 samples starting at sample 3, plus an optional extension leash ignores.
std::string foreignMeta(const std::string& datatype) {
  return R"({
  "global": {
    "core:datatype": ")" + datatype + R"(",
    "core:version": "1.2.0",
    "core:sample_rate": 2000000.0,
    "core:num_channels": 2,
    "core:recorder": "someone else's recorder",
    "core:hw": "USRP B210",
    "core:extensions": [
      {"name": "antenna", "version": "1.0.0", "optional": true},
      {"name": "spatial", "version": "1.1.0", "optional": false},
      {"name": "leash_tdm", "version": "1.0.0", "optional": false}
    ],
    "antenna:gain": 2.0,
    "spatial:num_elements": 9,
    "spatial:channel_index": 0,
    "leash_tdm:slot_samples": 2,
    "leash_tdm:settle_samples": 0,
    "leash_tdm:sequence": [0, 1, 2, 3, 4, 5, 6, 7],
    "leash_tdm:first_slot_start": 3,
    "leash_tdm:reference_element": 8
  },
  "captures": [
    {
      "core:sample_start": 0,
      "core:frequency": 2440000000,
      "core:datetime": "2026-05-01T12:00:00Z",
      "spatial:emitter_bearing": {"azimuth": 30.0, "elevation": 10.0},
      "spatial:element_geometry": [
        {"point": [0.0817, 0.0, 0.0]}, {"point": [0.0578, 0.0578, 0.0]}, {"point": [0.0, 0.0817, 0.0]},
        {"point": [-0.0578, 0.0578, 0.0]}, {"point": [-0.0817, 0.0, 0.0]}, {"point": [-0.0578, -0.0578, 0.0]},
        {"point": [0.0, -0.0817, 0.0]}, {"point": [0.0578, -0.0578, 0.0]}, {"point": [0.0, 0.0, 0.0]}
      ]
    }
  ],
  "annotations": [
    {"core:sample_start": 3, "core:sample_count": 32, "core:label": "two cycles"}
  ]
}
)";
}

/// 36 sample indices: 3 lead-in, 2 cycles of 16, 1 trailing. ch0 at index n = (n, -n), ch1 = (0.5, 0.25 n),
/// except index 3 (first sample of cycle 0), whose bytes are literal: ch0 = (1.0, -2.0), ch1 = (0.5, 0.75).
std::vector<unsigned char> foreignCf32Data() {
  std::vector<unsigned char> b;
  for (int n = 0; n < 36; ++n) {
    if (n == 3) {
      const unsigned char literal[16] = {0x00, 0x00, 0x80, 0x3F,   // 1.0f
                                         0x00, 0x00, 0x00, 0xC0,   // -2.0f
                                         0x00, 0x00, 0x00, 0x3F,   // 0.5f
                                         0x00, 0x00, 0x40, 0x3F};  // 0.75f
      b.insert(b.end(), literal, literal + 16);
      continue;
    }
    pushU32(b, floatBits(static_cast<float>(n)));
    pushU32(b, floatBits(static_cast<float>(-n)));
    pushU32(b, floatBits(0.5f));
    pushU32(b, floatBits(0.25f * static_cast<float>(n)));
  }
  return b;
}

TEST_F(SigmfTest, ReadsARecordingWrittenByAnotherProgram) {
  writeText(base("foreign.sigmf-meta"), foreignMeta("cf32_le"));
  writeBytes(base("foreign.sigmf-data"), foreignCf32Data());
  const SigmfAoaReader r(base("foreign.sigmf-meta"));
  const AoaRecordingInfo& info = r.info();
  EXPECT_EQ(info.datatype, SigmfDatatype::kCf32Le);
  EXPECT_EQ(info.sample_rate_hz, 2e6);
  EXPECT_EQ(info.hw, "USRP B210");
  EXPECT_EQ(info.num_samples, 36);
  EXPECT_EQ(info.cycle_interval_s, 0.0);
  EXPECT_EQ(info.schedule.cycleSamples(), 16);
  EXPECT_EQ(info.schedule.first_slot_start, 3);
  ASSERT_EQ(info.captures.size(), 1u);
  // SigMF azimuth 30 deg clockwise = 30 deg to the right of boresight = leash bearing -30 deg.
  EXPECT_NEAR(*info.captures[0].bearing_rad, deg2rad(-30.0), 1e-12);
  EXPECT_LT(*info.captures[0].bearing_rad, 0.0);
  EXPECT_NEAR(*info.captures[0].elevation_rad, deg2rad(10.0), 1e-12);
  EXPECT_EQ(info.captures[0].frequency_hz, 2.44e9);
  EXPECT_EQ(info.captures[0].datetime, "2026-05-01T12:00:00Z");
  ASSERT_EQ(info.geometry.p_AE.size(), 9u);
  EXPECT_EQ(info.geometry.p_AE[2], Eigen::Vector3d(0.0, 0.0817, 0.0));  // element 2 on +y: CCW numbering
  EXPECT_EQ(info.geometry.p_AE[8], Eigen::Vector3d::Zero());
  EXPECT_EQ(info.geometry.reference_element, 8);

  ASSERT_EQ(r.cycles().size(), 2u);
  EXPECT_EQ(r.cycles()[0].first_sample, 3);
  EXPECT_EQ(r.cycles()[1].first_sample, 19);
  EXPECT_EQ(r.cycles()[0].t_ns, 1500);   // 3 samples at 2 MHz
  EXPECT_EQ(r.cycles()[1].t_ns, 9500);   // 19 samples at 2 MHz
  AoaCycle out;
  r.readCycle(0, out);
  EXPECT_EQ(out.ch0[0], std::complex<float>(1.0f, -2.0f));
  EXPECT_EQ(out.ch1[0], std::complex<float>(0.5f, 0.75f));
  EXPECT_EQ(out.ch0[1], std::complex<float>(4.0f, -4.0f));
  EXPECT_EQ(out.ch1[15], std::complex<float>(0.5f, 0.25f * 18));
  r.readCycle(1, out);
  EXPECT_EQ(out.ch0[0], std::complex<float>(19.0f, -19.0f));
  EXPECT_EQ(out.ch0[15], std::complex<float>(34.0f, -34.0f));
  EXPECT_EQ(out.center_frequency_hz, 2.44e9);
}

TEST_F(SigmfTest, ReadsAForeignCi16RecordingWithUhdScale) {
  writeText(base("foreign16.sigmf-meta"), foreignMeta("ci16_le"));
  std::vector<unsigned char> b;
  for (int n = 0; n < 19; ++n) {  // 3 lead-in + 1 cycle
    // ch0 = (1, -1) counts, ch1 = (-32768, 32767) counts, written as literal little-endian bytes.
    const unsigned char sample[8] = {0x01, 0x00, 0xFF, 0xFF, 0x00, 0x80, 0xFF, 0x7F};
    b.insert(b.end(), sample, sample + 8);
  }
  writeBytes(base("foreign16.sigmf-data"), b);
  const std::string meta_with_short_annotation = [&] {
    Json m = Json::parse(foreignMeta("ci16_le"));
    m["annotations"][0]["core:sample_count"] = 16;
    return m.dump();
  }();
  writeText(base("foreign16.sigmf-meta"), meta_with_short_annotation);
  const SigmfAoaReader r(base("foreign16"));  // NAME without extension works too
  EXPECT_EQ(r.info().datatype, SigmfDatatype::kCi16Le);
  EXPECT_EQ(r.info().ci16_scale, 32767.0);
  ASSERT_EQ(r.cycles().size(), 1u);
  AoaCycle out;
  r.readCycle(0, out);
  EXPECT_FLOAT_EQ(out.ch0[5].real(), 1.0f / 32767.0f);
  EXPECT_FLOAT_EQ(out.ch0[5].imag(), -1.0f / 32767.0f);
  EXPECT_FLOAT_EQ(out.ch1[5].real(), -32768.0f / 32767.0f);
  EXPECT_FLOAT_EQ(out.ch1[5].imag(), 1.0f);
}

// ------------------------------------------------------------------------------------------------
// Errors: every message starts with the file's path and names the field and what was expected.

class SigmfErrorTest : public SigmfTest {
 protected:
  void SetUp() override {
    SigmfTest::SetUp();
    meta_path_ = base("rec.sigmf-meta");
    data_path_ = base("rec.sigmf-data");
    meta_ = Json::parse(foreignMeta("cf32_le"));
    writeBytes(data_path_, foreignCf32Data());
  }
  /// Writes meta_ and returns the reader's error message ("" if it did not throw).
  std::string errorOf() {
    writeText(meta_path_, meta_.dump(2));
    return errorOfFile();
  }
  std::string errorOfFile() const {
    try {
      const SigmfAoaReader r(meta_path_);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  }
  std::string meta_path_, data_path_;
  Json meta_;
};

TEST_F(SigmfErrorTest, ValidBaseline) { EXPECT_EQ(errorOf(), ""); }

TEST_F(SigmfErrorTest, UnreadableMeta) {
  const std::string missing = base("nothing.sigmf-meta");
  try {
    const SigmfAoaReader r(missing);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), missing + ": cannot open metadata file: No such file or directory");
  }
}

TEST_F(SigmfErrorTest, InvalidJsonNamesLineAndColumn) {
  writeText(meta_path_, "{\n  \"global\": {\n    \"core:datatype\": \"cf32_le\",\n  }\n}\n");
  EXPECT_EQ(errorOfFile(), meta_path_ +
                               ": invalid JSON: parse error at line 4, column 3: syntax error while parsing object key - "
                               "unexpected '}'; expected string literal");
}

TEST_F(SigmfErrorTest, TopLevelNotAnObject) {
  writeText(meta_path_, "[1, 2]");
  EXPECT_EQ(errorOfFile(), meta_path_ + ": expected a JSON object at the top level, got [1,2]");
}

TEST_F(SigmfErrorTest, MissingRequiredFields) {
  Json saved = meta_;
  meta_["global"].erase("core:datatype");
  EXPECT_EQ(errorOf(), meta_path_ + ": missing required field 'global.core:datatype'");
  meta_ = saved;
  meta_["global"].erase("core:version");
  EXPECT_EQ(errorOf(), meta_path_ + ": missing required field 'global.core:version'");
  meta_ = saved;
  meta_["global"].erase("leash_tdm:slot_samples");
  EXPECT_EQ(errorOf(), meta_path_ + ": missing required field 'global.leash_tdm:slot_samples'");
  meta_ = saved;
  meta_["global"].erase("core:sample_rate");
  EXPECT_EQ(errorOf(), meta_path_ + ": missing required field 'global.core:sample_rate'");
  meta_ = saved;
  meta_["global"].erase("spatial:num_elements");
  EXPECT_EQ(errorOf(), meta_path_ + ": missing required field 'global.spatial:num_elements'");
  meta_ = saved;
  meta_.erase("captures");
  EXPECT_EQ(errorOf(), meta_path_ + ": missing required field 'captures'");
  meta_ = saved;
  meta_["captures"][0].erase("core:frequency");
  EXPECT_EQ(errorOf(), meta_path_ + ": missing required field 'captures[0].core:frequency'");
  meta_ = saved;
  meta_["captures"][0].erase("core:sample_start");
  EXPECT_EQ(errorOf(), meta_path_ + ": missing required field 'captures[0].core:sample_start'");
}

TEST_F(SigmfErrorTest, WrongTypesAndRanges) {
  Json saved = meta_;
  meta_["global"]["leash_tdm:slot_samples"] = "2";
  EXPECT_EQ(errorOf(), meta_path_ + ": global.leash_tdm:slot_samples: expected an integer in [2, 1073741824], got \"2\"");
  meta_ = saved;
  meta_["global"]["leash_tdm:settle_samples"] = 2;
  EXPECT_EQ(errorOf(), meta_path_ + ": global.leash_tdm:settle_samples: expected an integer in [0, 1], got 2");
  meta_ = saved;
  meta_["global"]["leash_tdm:sequence"][3] = 9;
  EXPECT_EQ(errorOf(), meta_path_ + ": global.leash_tdm:sequence[3]: expected an integer in [0, 8], got 9");
  meta_ = saved;
  meta_["global"]["core:sample_rate"] = -1.0;
  EXPECT_EQ(errorOf(), meta_path_ + ": global.core:sample_rate: expected a number > 0 (Hz), got -1.0");
  meta_ = saved;
  meta_["global"]["spatial:channel_index"] = 1;
  EXPECT_EQ(errorOf(), meta_path_ +
                           ": global.spatial:channel_index: expected 0 (the dataset holds all channels; leash_tdm maps "
                           "them to elements), got 1");
  meta_ = saved;
  meta_["captures"][0]["spatial:emitter_bearing"]["azimuth"] = "north";
  EXPECT_EQ(errorOf(), meta_path_ + ": captures[0].spatial:emitter_bearing.azimuth: expected a number, got \"north\"");
  meta_ = saved;
  meta_["captures"][0]["spatial:element_geometry"].erase(8);
  EXPECT_EQ(errorOf(), meta_path_ +
                           ": captures[0].spatial:element_geometry: expected 9 cartesian_points (spatial:num_elements), "
                           "got 8");
  meta_ = saved;
  meta_["captures"][0]["spatial:element_geometry"][4] = Json{{"point", {1.0, 2.0}}};
  EXPECT_EQ(errorOf(), meta_path_ + ": captures[0].spatial:element_geometry[4].point: expected [x, y, z] in metres, got [1.0,2.0]");
  meta_ = saved;
  meta_["global"]["leash_tdm:cycle_interval_s"] = 1e-6;
  EXPECT_EQ(errorOf(), meta_path_ +
                           ": global.leash_tdm:cycle_interval_s: expected 0 (contiguous) or at least the cycle duration "
                           "8e-06 s, got 1e-06");
  meta_ = saved;
  meta_["global"]["core:version"] = "0.0.2";
  EXPECT_EQ(errorOf(), meta_path_ + ": global.core:version: expected a SigMF 1.x.y version, got \"0.0.2\"");
}

TEST_F(SigmfErrorTest, UnknownDatatypeListsSupported) {
  meta_["global"]["core:datatype"] = "ci8";
  EXPECT_EQ(errorOf(), meta_path_ + ": global.core:datatype: unsupported datatype \"ci8\"; supported: cf32_le, ci16_le");
  meta_["global"]["core:datatype"] = "cf32_be";
  EXPECT_EQ(errorOf(), meta_path_ + ": global.core:datatype: unsupported datatype \"cf32_be\"; supported: cf32_le, ci16_le");
}

TEST_F(SigmfErrorTest, WrongNumChannels) {
  meta_["global"]["core:num_channels"] = 9;
  EXPECT_EQ(errorOf(), meta_path_ +
                           ": global.core:num_channels: expected 2 (channel 0 the switched array port, channel 1 the "
                           "reference antenna), got 9");
  meta_["global"].erase("core:num_channels");  // SigMF's default is 1
  EXPECT_EQ(errorOf(), meta_path_ +
                           ": global.core:num_channels: expected 2 (channel 0 the switched array port, channel 1 the "
                           "reference antenna), got 1");
}

TEST_F(SigmfErrorTest, UndeclaredOrUnsupportedExtension) {
  Json saved = meta_;
  meta_["global"]["core:extensions"].erase(0);  // antenna:gain stays
  EXPECT_EQ(errorOf(), meta_path_ +
                           ": global.antenna:gain: uses extension namespace 'antenna', which global.core:extensions "
                           "does not declare");
  meta_ = saved;
  meta_["captures"][0]["signal:detail"] = Json::object();
  EXPECT_EQ(errorOf(), meta_path_ +
                           ": captures[0].signal:detail: uses extension namespace 'signal', which global.core:extensions "
                           "does not declare");
  meta_ = saved;
  meta_["global"]["core:extensions"][0]["optional"] = false;
  EXPECT_EQ(errorOf(), meta_path_ +
                           ": global.core:extensions[0]: extension 'antenna' is required (optional: false) but leash "
                           "supports only spatial 1.x and leash_tdm 1.x");
  meta_ = saved;
  meta_["global"]["core:extensions"][2]["version"] = "2.0.0";
  EXPECT_EQ(errorOf(), meta_path_ + ": global.core:extensions: leash_tdm version \"2.0.0\" is not supported (expected 1.x.y)");
  meta_ = saved;
  meta_["global"]["core:extensions"][1] = "spatial";
  EXPECT_EQ(errorOf(), meta_path_ +
                           ": global.core:extensions[1]: expected {\"name\": string, \"version\": string, \"optional\": "
                           "boolean}, got \"spatial\"");
  // A plain SigMF recording without the schedule.
  meta_ = saved;
  meta_["global"]["core:extensions"].erase(2);
  for (const char* k : {"leash_tdm:slot_samples", "leash_tdm:settle_samples", "leash_tdm:sequence",
                        "leash_tdm:first_slot_start", "leash_tdm:reference_element"})
    meta_["global"].erase(k);
  EXPECT_EQ(errorOf(), meta_path_ +
                           ": global.core:extensions: does not declare the leash_tdm extension (the TDM slot schedule), "
                           "so this is not an AoA recording of the switched array");
}

TEST_F(SigmfErrorTest, CapturesNotAscending) {
  Json second = meta_["captures"][0];
  second["core:sample_start"] = 0;
  meta_["captures"].push_back(second);
  EXPECT_EQ(errorOf(), meta_path_ +
                           ": captures[1].core:sample_start: expected captures sorted by ascending core:sample_start, "
                           "got 0 after 0");
}

TEST_F(SigmfErrorTest, NoGeometry) {
  meta_["captures"][0].erase("spatial:element_geometry");
  EXPECT_EQ(errorOf(), meta_path_ +
                           ": captures: no capture carries a known spatial:element_geometry (the estimators need the "
                           "element positions)");
  meta_["captures"][0]["spatial:element_geometry"] = Json::array();
  for (int i = 0; i < 9; ++i) meta_["captures"][0]["spatial:element_geometry"].push_back(Json{{"unknown", true}});
  EXPECT_EQ(errorOf(), meta_path_ +
                           ": captures: no capture carries a known spatial:element_geometry (the estimators need the "
                           "element positions)");
}

TEST_F(SigmfErrorTest, DataFileMissing) {
  fs::remove(data_path_);
  EXPECT_EQ(errorOf(), data_path_ + ": cannot open data file: No such file or directory");
}

TEST_F(SigmfErrorTest, DataTruncatedMidSample) {
  std::vector<unsigned char> b = foreignCf32Data();
  b.resize(b.size() - 3);
  writeBytes(data_path_, b);
  EXPECT_EQ(errorOf(), data_path_ +
                           ": truncated: 573 bytes is not a whole number of samples (2 channels x 8 bytes of cf32_le = "
                           "16 bytes per sample index)");
}

TEST_F(SigmfErrorTest, AnnotationBeyondTheData) {
  meta_["annotations"][0]["core:sample_count"] = 40;
  EXPECT_EQ(errorOf(), meta_path_ + ": annotations[0]: ends at sample 43 (core:sample_start 3 + core:sample_count 40), "
                                    "which is beyond the end of the data (36 samples in " + data_path_ + ")");
  // The same file whose data lost whole samples at the end: the sizes disagree.
  meta_["annotations"][0]["core:sample_count"] = 32;
  std::vector<unsigned char> b = foreignCf32Data();
  b.resize(20 * 16);
  writeBytes(data_path_, b);
  EXPECT_EQ(errorOf(), meta_path_ + ": annotations[0]: ends at sample 35 (core:sample_start 3 + core:sample_count 32), "
                                    "which is beyond the end of the data (20 samples in " + data_path_ + ")");
}

TEST_F(SigmfErrorTest, CaptureBeyondTheData) {
  Json second = meta_["captures"][0];
  second["core:sample_start"] = 100;
  meta_["captures"].push_back(second);
  EXPECT_EQ(errorOf(), meta_path_ + ": captures[1].core:sample_start: 100 is beyond the end of the data (36 samples in " +
                           data_path_ + ")");
}

// Numbers beyond double range: nlohmann throws out_of_range (not parse_error) while parsing; found by
// fuzzing (reproducers sigmf_number_overflow_min.sigmf-meta, sigmf_fuzz_minimized.sigmf-meta).
TEST_F(SigmfErrorTest, NumberBeyondDoubleRangeIsInvalidJson) {
  writeText(meta_path_, "{\"global\": 1e999}");
  EXPECT_EQ(errorOfFile(), meta_path_ + ": invalid JSON: number overflow parsing '1e999'");
  writeText(meta_path_, "8E677");
  EXPECT_EQ(errorOfFile(), meta_path_ + ": invalid JSON: number overflow parsing '8E677'");
  std::string text = meta_.dump();
  const std::string rate = "\"core:sample_rate\":2000000.0";
  ASSERT_NE(text.find(rate), std::string::npos);
  text.replace(text.find(rate), rate.size(), "\"core:sample_rate\":0.0567E2455");
  writeText(meta_path_, text);
  EXPECT_EQ(errorOfFile(), meta_path_ + ": invalid JSON: number overflow parsing '0.0567E2455'");
}

// A first slot start near INT64_MAX overflowed the cycle grid (first_slot_start + k * cycle) and then
// indexed cycles without end (reproducer sigmf_first_slot_start_overflow.sigmf-meta).
TEST_F(SigmfErrorTest, FirstSlotStartBeyondTheData) {
  meta_["global"]["leash_tdm:first_slot_start"] = 9223372036854775000LL;
  EXPECT_EQ(errorOf(), meta_path_ + ": global.leash_tdm:first_slot_start: 9223372036854775000 is beyond the end of "
                                    "the data (36 samples in " + data_path_ + ")");
  meta_["global"]["leash_tdm:first_slot_start"] = 36;  // at the end: valid, no full cycle
  EXPECT_EQ(errorOf(), "");
  EXPECT_TRUE(SigmfAoaReader(meta_path_).cycles().empty());
}

// Cycle times are int64 ns: a sample rate or cycle interval putting a cycle beyond 1e9 s is bad input
// (llround of 1e300 is undefined).
TEST_F(SigmfErrorTest, CycleTimesBeyondTheClock) {
  const Json saved = meta_;
  meta_["global"]["core:sample_rate"] = 1e-300;
  EXPECT_EQ(errorOf(), meta_path_ + ": cycle 0 would start at 3e+300 s (leash_tdm:first_slot_start / core:sample_rate "
                                    "+ k x the cycle interval 1.6e+301 s), beyond the 1e9 s (about 31 years) of "
                                    "leash's clock");
  meta_ = saved;
  meta_["global"]["leash_tdm:cycle_interval_s"] = 1e300;
  EXPECT_EQ(errorOf(), meta_path_ + ": cycle 1 would start at 1e+300 s (leash_tdm:first_slot_start / core:sample_rate "
                                    "+ k x the cycle interval 1e+300 s), beyond the 1e9 s (about 31 years) of "
                                    "leash's clock");
}

// ------------------------------------------------------------------------------------------------
// Robustness: corrupt files give InputError (or read fine), never a crash or another exception.

TEST_F(SigmfErrorTest, TruncatedMetaNeverCrashes) {
  const std::string text = meta_.dump();
  for (std::size_t n = 0; n < text.size(); n += (n < 64 || n + 64 > text.size()) ? 1 : 5) {
    writeText(meta_path_, text.substr(0, n));
    EXPECT_NE(errorOfFile(), "") << n;  // a strict prefix of a JSON object is never valid JSON
  }
}

TEST_F(SigmfErrorTest, TruncatedDataNeverCrashes) {
  meta_["annotations"] = Json::array();  // so that shorter data is legal
  writeText(meta_path_, meta_.dump());
  const std::vector<unsigned char> full = foreignCf32Data();
  for (std::size_t n = 0; n <= full.size(); ++n) {
    writeBytes(data_path_, std::vector<unsigned char>(full.begin(), full.begin() + static_cast<std::ptrdiff_t>(n)));
    const std::string err = errorOfFile();
    if (n % 16 != 0) {
      EXPECT_NE(err.find(": truncated: "), std::string::npos) << n;
    } else if (n / 16 < 3) {  // the data ends before leash_tdm:first_slot_start 3
      EXPECT_NE(err.find(": global.leash_tdm:first_slot_start: 3 is beyond the end of the data"), std::string::npos)
          << n;
    } else {
      ASSERT_EQ(err, "") << n;
      const SigmfAoaReader r(meta_path_);
      const std::size_t samples = n / 16;
      EXPECT_EQ(r.cycles().size(), samples >= 3 ? (samples - 3) / 16 : 0u) << n;
      AoaCycle out;
      for (std::size_t k = 0; k < r.cycles().size(); ++k) r.readCycle(k, out);
    }
  }
}

TEST_F(SigmfErrorTest, GarbageMetaNeverCrashes) {
  Rng rng(7, "test_recorded/garbage");
  for (int trial = 0; trial < 200; ++trial) {
    std::string garbage(static_cast<std::size_t>(rng.uniformInt(0, 400)), '\0');
    for (char& c : garbage) c = static_cast<char>(rng.uniformInt(0, 255));
    if (trial % 2 == 1) garbage = "{\"global\": " + garbage;  // get past the first byte sometimes
    writeText(meta_path_, garbage);
    EXPECT_NE(errorOfFile(), "") << trial;
  }
}

TEST_F(SigmfErrorTest, EveryFieldWithAWrongValueNeverCrashes) {
  const Json valid = meta_;
  const Json flat = valid.flatten();
  const std::vector<Json> bad_values{Json("x"), Json(nullptr), Json(-1), Json(1e300), Json::array(), Json::object(),
                                     Json(true), Json(std::numeric_limits<std::uint64_t>::max())};
  int accepted = 0, rejected = 0;
  for (auto it = flat.begin(); it != flat.end(); ++it) {
    for (const Json& bad : bad_values) {
      meta_ = valid;
      meta_[Json::json_pointer(it.key())] = bad;
      try {
        writeText(meta_path_, meta_.dump());
        const SigmfAoaReader r(meta_path_);
        AoaCycle out;
        for (std::size_t k = 0; k < r.cycles().size(); ++k) r.readCycle(k, out);
        ++accepted;
      } catch (const InputError& e) {
        ++rejected;
        EXPECT_EQ(std::string(e.what()).rfind(meta_path_ + ": ", 0), 0u) << e.what();
      }
    }
  }
  EXPECT_GT(rejected, 0);
  EXPECT_GT(accepted, 0);  // e.g. a wrong core:recorder or annotation label is not leash's business
}

}  // namespace
}  // namespace leash::recorded

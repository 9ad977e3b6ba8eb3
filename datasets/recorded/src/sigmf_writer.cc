#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "leash/core/angles.h"
#include "leash/core/error.h"
#include "leash/recorded/sigmf.h"
#include "sigmf_internal.h"

namespace leash::recorded {
namespace {

using internal::putF32Le;
using internal::putI16Le;

void checkHeader(const AoaRecordingInfo& h) {
  auto fail = [](const std::string& m) { throw std::invalid_argument("SigmfAoaWriter: " + m); };
  if (!(h.sample_rate_hz > 0) || !std::isfinite(h.sample_rate_hz))
    fail("sample_rate_hz must be a finite number > 0, got " + std::to_string(h.sample_rate_hz));
  try {
    h.schedule.validate();
  } catch (const std::invalid_argument& e) {
    fail(std::string("schedule.") + e.what());
  }
  const int n = static_cast<int>(h.geometry.p_AE.size());
  if (n < 2) fail("geometry must have at least 2 elements, got " + std::to_string(n));
  if (h.geometry.reference_element != h.schedule.reference_element)
    fail("geometry.reference_element (" + std::to_string(h.geometry.reference_element) +
         ") differs from schedule.reference_element (" + std::to_string(h.schedule.reference_element) + ")");
  if (h.schedule.reference_element >= n)
    fail("schedule.reference_element " + std::to_string(h.schedule.reference_element) + " is not an element of the " +
         std::to_string(n) + "-element geometry");
  for (int e : h.schedule.sequence)
    if (e >= n)
      fail("schedule.sequence entry " + std::to_string(e) + " is not an element of the " + std::to_string(n) +
           "-element geometry");
  const double cycle_s = h.schedule.cycleSamples() / h.sample_rate_hz;
  if (!(h.cycle_interval_s >= 0) || (h.cycle_interval_s > 0 && h.cycle_interval_s < cycle_s * (1 - 1e-9)))
    fail("cycle_interval_s must be 0 (contiguous) or at least the cycle duration " + std::to_string(cycle_s) +
         " s, got " + std::to_string(h.cycle_interval_s));
  if (h.datatype == SigmfDatatype::kCi16Le && !(h.ci16_scale > 0 && std::isfinite(h.ci16_scale)))
    fail("ci16_scale must be a finite number > 0, got " + std::to_string(h.ci16_scale));
}

}  // namespace

SigmfAoaWriter::SigmfAoaWriter(const std::string& path, const AoaRecordingInfo& header) : header_(header) {
  checkHeader(header_);
  header_.captures.clear();
  header_.num_samples = 0;
  const internal::SigmfPaths paths = internal::sigmfPaths(path);
  meta_path_ = paths.meta;
  data_path_ = paths.data;
  data_ = std::fopen(data_path_.c_str(), "wb");
  if (!data_) throw InputError(data_path_ + ": cannot create data file: " + std::strerror(errno));
}

SigmfAoaWriter::~SigmfAoaWriter() {
  try {
    finish();
  } catch (...) {
    // Documented: the destructor cannot report errors; call finish() to see them.
  }
  if (data_) std::fclose(data_);
}

void SigmfAoaWriter::beginCapture(double frequency_hz, std::optional<double> bearing_rad,
                                  std::optional<double> elevation_rad, const std::string& datetime) {
  if (finished_) throw std::logic_error("SigmfAoaWriter::beginCapture: called after finish()");
  SigmfCapture c;
  c.sample_start = samples_written_;
  c.frequency_hz = frequency_hz;
  c.bearing_rad = bearing_rad;
  c.elevation_rad = elevation_rad;
  c.datetime = datetime;
  c.element_geometry = header_.geometry.p_AE;
  if (!header_.captures.empty() && header_.captures.back().sample_start == samples_written_)
    header_.captures.back() = std::move(c);  // the previous segment is empty: replace it
  else
    header_.captures.push_back(std::move(c));
}

void SigmfAoaWriter::writeRaw(const std::complex<float>* ch0, const std::complex<float>* ch1, std::size_t count) {
  if (count == 0) return;
  const std::size_t sb = sigmfSampleBytes(header_.datatype);
  buffer_.resize(count * 2 * sb);
  unsigned char* p = buffer_.data();
  if (header_.datatype == SigmfDatatype::kCf32Le) {
    for (std::size_t i = 0; i < count; ++i, p += 16) {
      putF32Le(p, ch0[i].real());
      putF32Le(p + 4, ch0[i].imag());
      putF32Le(p + 8, ch1[i].real());
      putF32Le(p + 12, ch1[i].imag());
    }
  } else {
    const double s = header_.ci16_scale;
    for (std::size_t i = 0; i < count; ++i, p += 8) {
      putI16Le(p, internal::quantizeCi16(ch0[i].real(), s));
      putI16Le(p + 2, internal::quantizeCi16(ch0[i].imag(), s));
      putI16Le(p + 4, internal::quantizeCi16(ch1[i].real(), s));
      putI16Le(p + 6, internal::quantizeCi16(ch1[i].imag(), s));
    }
  }
  if (std::fwrite(buffer_.data(), 1, buffer_.size(), data_) != buffer_.size())
    throw InputError(data_path_ + ": write failed: " + std::strerror(errno));
  samples_written_ += static_cast<std::int64_t>(count);
}

void SigmfAoaWriter::writeZeros(std::int64_t count) {
  const std::vector<std::complex<float>> zeros(static_cast<std::size_t>(std::min<std::int64_t>(count, 65536)));
  while (count > 0) {
    const auto n = static_cast<std::size_t>(std::min<std::int64_t>(count, static_cast<std::int64_t>(zeros.size())));
    writeRaw(zeros.data(), zeros.data(), n);
    count -= static_cast<std::int64_t>(n);
  }
}

void SigmfAoaWriter::writeSamples(const std::complex<float>* ch0, const std::complex<float>* ch1, std::size_t count) {
  if (finished_) throw std::logic_error("SigmfAoaWriter::writeSamples: called after finish()");
  writeRaw(ch0, ch1, count);
}

void SigmfAoaWriter::writeCycle(const AoaCycle& cycle) {
  if (finished_) throw std::logic_error("SigmfAoaWriter::writeCycle: called after finish()");
  const auto c = static_cast<std::size_t>(header_.schedule.cycleSamples());
  if (cycle.ch0.size() != c || cycle.ch1.size() != c)
    throw std::invalid_argument("SigmfAoaWriter::writeCycle: expected " + std::to_string(c) +
                                " samples per channel (one cycle), got ch0 " + std::to_string(cycle.ch0.size()) +
                                ", ch1 " + std::to_string(cycle.ch1.size()));
  if (cycle.sample_rate_hz != header_.sample_rate_hz)
    throw std::invalid_argument("SigmfAoaWriter::writeCycle: cycle sample_rate_hz " +
                                std::to_string(cycle.sample_rate_hz) + " differs from the recording's " +
                                std::to_string(header_.sample_rate_hz));
  // Pad up to the next grid position first_slot_start + k * cycleSamples.
  const std::int64_t fss = header_.schedule.first_slot_start;
  std::int64_t next = fss;
  if (samples_written_ > fss) {
    const std::int64_t cs = static_cast<std::int64_t>(c);
    next = fss + ((samples_written_ - fss + cs - 1) / cs) * cs;
  }
  if (header_.captures.empty() || header_.captures.back().frequency_hz != cycle.center_frequency_hz) {
    const SigmfCapture* last = header_.captures.empty() ? nullptr : &header_.captures.back();
    beginCapture(cycle.center_frequency_hz, last ? last->bearing_rad : std::nullopt,
                 last ? last->elevation_rad : std::nullopt);
  }
  writeZeros(next - samples_written_);
  writeRaw(cycle.ch0.data(), cycle.ch1.data(), c);
}

void SigmfAoaWriter::finish() {
  if (finished_) return;
  finished_ = true;
  const bool ok = std::fflush(data_) == 0;
  const int close_rc = std::fclose(data_);
  data_ = nullptr;
  if (!ok || close_rc != 0) throw InputError(data_path_ + ": write failed: " + std::strerror(errno));

  using Json = nlohmann::ordered_json;
  const AoaRecordingInfo& h = header_;
  Json global;
  global["core:datatype"] = sigmfDatatypeName(h.datatype);
  global["core:version"] = internal::kSigmfVersion;
  global["core:sample_rate"] = h.sample_rate_hz;
  global["core:num_channels"] = 2;
  global["core:recorder"] = "leash";
  if (!h.description.empty()) global["core:description"] = h.description;
  if (!h.author.empty()) global["core:author"] = h.author;
  if (!h.hw.empty()) global["core:hw"] = h.hw;
  global["core:extensions"] = Json::array(
      {Json{{"name", "spatial"}, {"version", internal::kSpatialVersion}, {"optional", false}},
       Json{{"name", "leash_tdm"}, {"version", internal::kLeashTdmVersion}, {"optional", false}}});
  global["spatial:num_elements"] = h.geometry.p_AE.size();
  global["spatial:channel_index"] = 0;
  global["leash_tdm:slot_samples"] = h.schedule.slot_samples;
  global["leash_tdm:settle_samples"] = h.schedule.settle_samples;
  global["leash_tdm:sequence"] = h.schedule.sequence;
  global["leash_tdm:first_slot_start"] = h.schedule.first_slot_start;
  global["leash_tdm:reference_element"] = h.schedule.reference_element;
  global["leash_tdm:cycle_interval_s"] = h.cycle_interval_s;
  if (h.datatype == SigmfDatatype::kCi16Le) global["leash_tdm:ci16_scale"] = h.ci16_scale;

  Json captures = Json::array();
  for (const SigmfCapture& c : h.captures) {
    Json j;
    j["core:sample_start"] = c.sample_start;
    j["core:frequency"] = c.frequency_hz;
    if (!c.datetime.empty()) j["core:datetime"] = c.datetime;
    Json geometry = Json::array();
    for (const Eigen::Vector3d& p : c.element_geometry) geometry.push_back(Json{{"point", {p.x(), p.y(), p.z()}}});
    j["spatial:element_geometry"] = std::move(geometry);
    if (c.bearing_rad || c.elevation_rad) {
      Json b = Json::object();
      if (c.bearing_rad) b["azimuth"] = sigmfAzimuthFromBearing(*c.bearing_rad);
      if (c.elevation_rad) b["elevation"] = rad2deg(*c.elevation_rad);
      j["spatial:emitter_bearing"] = std::move(b);
    }
    captures.push_back(std::move(j));
  }
  if (captures.empty()) {
    // Nothing was written: one segment at 0 so the file stays valid SigMF (no frequency is known).
    Json j;
    j["core:sample_start"] = 0;
    captures.push_back(std::move(j));
  }
  Json meta;
  meta["global"] = std::move(global);
  meta["captures"] = std::move(captures);
  meta["annotations"] = Json::array();

  const std::string tmp = meta_path_ + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw InputError(tmp + ": cannot create metadata file: " + std::strerror(errno));
    out << meta.dump(2) << '\n';
    out.close();
    if (!out) throw InputError(tmp + ": write failed");
  }
  if (std::rename(tmp.c_str(), meta_path_.c_str()) != 0)
    throw InputError(meta_path_ + ": cannot rename " + tmp + ": " + std::strerror(errno));
}

}  // namespace leash::recorded

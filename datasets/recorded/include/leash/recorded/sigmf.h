#pragma once
/// @file sigmf.h
/// AoA recordings of the switched array as SigMF 1.2 datasets (`NAME.sigmf-meta` + `NAME.sigmf-data`),
/// the format real users record in (DESIGN.md, "AoA recordings (SigMF)").
///
/// Layout: two interleaved channels per sample index (ch0 = switched ring port, ch1 = centre reference
/// antenna), the canonical `spatial` extension v1.1.0 for the array geometry and the ground-truth
/// bearing, and this project's `leash_tdm` extension v1.0.0 for the slot schedule
/// (datasets/recorded/leash_tdm.sigmf-ext.md documents every field).
///
/// Bearings: SigMF's `spatial:emitter_bearing.azimuth` is in degrees increasing clockwise seen from
/// above (boresight on +X); leash bearings are radians counter-clockwise from +x_A:
/// `bearing_rad = wrapToPi(-deg2rad(azimuth_deg))`. Elevation is degrees above the horizon in both.

#include <complex>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "leash/core/aoa_sensor.h"
#include "leash/core/time.h"

namespace leash::recorded {

/// Sample formats of the dataset file: complex float32 or complex int16, both little-endian.
enum class SigmfDatatype { kCf32Le, kCi16Le };

/// The SigMF spelling of a datatype ("cf32_le", "ci16_le").
const char* sigmfDatatypeName(SigmfDatatype datatype);
/// Bytes of one complex sample of one channel (8 for cf32_le, 4 for ci16_le).
std::size_t sigmfSampleBytes(SigmfDatatype datatype);

/// SigMF `spatial` azimuth (degrees, clockwise from +X seen from above) -> leash bearing (radians,
/// counter-clockwise from +x), wrapped to [-pi, pi).
double bearingFromSigmfAzimuth(double azimuth_deg);
/// leash bearing (radians, counter-clockwise from +x) -> SigMF azimuth in degrees, wrapped to [0, 360).
double sigmfAzimuthFromBearing(double bearing_rad);

/// One SigMF capture segment. Sample indices are dataset-relative (absolute index minus
/// `global.core:offset`), i.e. direct indices into the data file.
struct SigmfCapture {
  std::int64_t sample_start = 0;              ///< first sample of the segment (dataset index)
  double frequency_hz = 0;                    ///< receiver centre frequency `core:frequency` [Hz]
  std::optional<double> bearing_rad;          ///< ground truth, leash convention (CCW from +x) [rad]
  std::optional<double> elevation_rad;        ///< ground truth elevation above the horizon [rad]
  std::vector<Eigen::Vector3d> element_geometry;  ///< `spatial:element_geometry` [m]; empty if absent
                                                  ///< or if any point is `unknown`
  std::string datetime;                       ///< `core:datetime` (ISO-8601 UTC), empty if absent
};

/// Everything a recording's metadata says, in leash types.
struct AoaRecordingInfo {
  SigmfDatatype datatype = SigmfDatatype::kCf32Le;  ///< sample format of the data file
  double sample_rate_hz = 1e6;                      ///< complex sample rate of both channels [Hz]
  TdmSchedule schedule;                             ///< the switched port's slot schedule
  ArrayGeometry geometry;                           ///< element positions [m] (0..7 ring, 8 centre)
  double cycle_interval_s = 0;  ///< time between starts of consecutive cycles in the file [s];
                                ///< 0 = contiguous (the cycle duration cycleSamples / sample_rate_hz)
  double ci16_scale = 32767.0;  ///< ci16_le only: int16 counts per unit float amplitude (the reader
                                ///< divides by it, the writer multiplies and saturates)
  std::vector<SigmfCapture> captures;  ///< capture segments, ascending sample_start
  std::string description;             ///< `core:description`
  std::string author;                  ///< `core:author`
  std::string hw;                      ///< `core:hw`
  std::int64_t num_samples = 0;        ///< samples per channel in the data file (reader only)

  /// The time between starts of consecutive cycles actually used [s]: cycle_interval_s, or the cycle
  /// duration when cycle_interval_s is 0.
  double effectiveCycleIntervalS() const;
};

/// Writes one AoA recording: NAME.sigmf-data incrementally while cycles arrive, NAME.sigmf-meta on
/// finish() (written to a temporary file and renamed, so a meta file exists only for a finished
/// recording). Cycles are laid on the grid `first_slot_start + k * cycleSamples`; writeCycle() pads
/// with zero samples up to the next grid position when needed.
class SigmfAoaWriter {
 public:
  /// `path` is NAME, NAME.sigmf-meta or NAME.sigmf-data. `header` gives datatype, rate, schedule,
  /// geometry, cycle_interval_s, ci16_scale and the text fields (captures and num_samples are ignored).
  /// Throws std::invalid_argument for an inconsistent header (rate <= 0, invalid schedule, geometry
  /// size or reference element not matching the schedule, cycle_interval_s shorter than a cycle),
  /// InputError if the data file cannot be created.
  SigmfAoaWriter(const std::string& path, const AoaRecordingInfo& header);
  SigmfAoaWriter(const SigmfAoaWriter&) = delete;
  SigmfAoaWriter& operator=(const SigmfAoaWriter&) = delete;
  /// Calls finish(); errors are swallowed (call finish() yourself to see them).
  ~SigmfAoaWriter();

  /// Starts a new capture segment at the current write position (a new segment starts wherever the
  /// ground truth changes). `bearing_rad` is leash's convention (CCW from +x); it is stored as SigMF's
  /// clockwise azimuth. `datetime` is an ISO-8601 UTC string or empty. Calling it twice without
  /// writing in between replaces the empty segment. Throws std::logic_error after finish().
  void beginCapture(double frequency_hz, std::optional<double> bearing_rad, std::optional<double> elevation_rad,
                    const std::string& datetime = "");
  /// Appends one full cycle (ch0 and ch1 must hold cycleSamples() samples, sample_rate_hz must equal
  /// the header's). Without a capture, or when the cycle's centre frequency differs from the current
  /// capture's, a capture is started first (keeping the current ground truth). For ci16_le the
  /// samples are multiplied by ci16_scale, rounded and saturated to [-32768, 32767] (NaN -> 0).
  /// Throws std::invalid_argument for a mis-sized cycle, std::logic_error after finish(),
  /// InputError on a write failure.
  void writeCycle(const AoaCycle& cycle);
  /// Appends `count` raw sample pairs (e.g. a lead-in before first_slot_start, or a partial cycle).
  void writeSamples(const std::complex<float>* ch0, const std::complex<float>* ch1, std::size_t count);
  /// Samples per channel written so far (the next write position).
  std::int64_t samplesWritten() const { return samples_written_; }
  /// Closes the data file and writes NAME.sigmf-meta atomically. Idempotent. Throws InputError if a
  /// file cannot be written.
  void finish();

  /// Path of the data file (NAME.sigmf-data).
  const std::string& dataPath() const { return data_path_; }
  /// Path of the metadata file (NAME.sigmf-meta).
  const std::string& metaPath() const { return meta_path_; }

 private:
  void writeZeros(std::int64_t count);
  void writeRaw(const std::complex<float>* ch0, const std::complex<float>* ch1, std::size_t count);

  AoaRecordingInfo header_;
  std::string meta_path_;
  std::string data_path_;
  std::FILE* data_ = nullptr;
  std::vector<unsigned char> buffer_;
  std::int64_t samples_written_ = 0;
  bool finished_ = false;
};

/// Reads an AoA recording: parses and validates NAME.sigmf-meta, memory-maps NAME.sigmf-data
/// read-only and indexes every full TDM cycle.
class SigmfAoaReader {
 public:
  /// `meta_path` is NAME.sigmf-meta (NAME or NAME.sigmf-data are accepted too). Throws InputError,
  /// message starting with the offending file's path and naming the field and what was expected:
  /// unreadable or invalid metadata, a missing or ill-typed required field, an unsupported datatype,
  /// num_channels != 2, an undeclared or unsupported extension, captures not ascending, a missing or
  /// truncated data file, metadata that points beyond the end of the data (a capture, an annotation,
  /// leash_tdm:first_slot_start), a number beyond double range ("invalid JSON: number overflow ..."),
  /// and a cycle time beyond 1e9 s (a tiny sample rate or a huge cycle interval).
  explicit SigmfAoaReader(const std::string& meta_path);
  ~SigmfAoaReader();
  SigmfAoaReader(const SigmfAoaReader&) = delete;
  SigmfAoaReader& operator=(const SigmfAoaReader&) = delete;

  /// The recording's metadata (num_samples filled from the data file size).
  const AoaRecordingInfo& info() const { return info_; }

  /// One full cycle in the data file.
  struct CycleRef {
    std::int64_t first_sample;  ///< dataset index of the cycle's first sample
    int capture;                ///< index into info().captures of the segment holding the cycle
    TimeNs t_ns;                ///< first_slot_start / rate + k * effectiveCycleIntervalS(), k = grid index
  };
  /// Every full cycle, in file order: aligned at first_slot_start + k * cycleSamples and lying
  /// wholly inside one capture segment (cycles straddling a segment boundary are skipped).
  const std::vector<CycleRef>& cycles() const { return cycles_; }
  /// Fills `out` with cycle k: ch0/ch1 (float; ci16 divided by ci16_scale), t_ns, sample rate and the
  /// capture's centre frequency. Reuses out's storage. Throws std::out_of_range if k >= cycles().size().
  void readCycle(std::size_t k, AoaCycle& out) const;

  /// The metadata file's path.
  const std::string& metaPath() const { return meta_path_; }
  /// The data file's path.
  const std::string& dataPath() const { return data_path_; }

 private:
  std::string meta_path_;
  std::string data_path_;
  AoaRecordingInfo info_;
  std::vector<CycleRef> cycles_;
  const unsigned char* map_ = nullptr;
  std::size_t map_bytes_ = 0;
};

}  // namespace leash::recorded

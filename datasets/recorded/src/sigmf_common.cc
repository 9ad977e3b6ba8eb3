#include "leash/recorded/sigmf.h"

#include "leash/core/angles.h"

namespace leash::recorded {

const char* sigmfDatatypeName(SigmfDatatype datatype) {
  return datatype == SigmfDatatype::kCi16Le ? "ci16_le" : "cf32_le";
}

std::size_t sigmfSampleBytes(SigmfDatatype datatype) { return datatype == SigmfDatatype::kCi16Le ? 4 : 8; }

double bearingFromSigmfAzimuth(double azimuth_deg) { return wrapToPi(-deg2rad(azimuth_deg)); }

double sigmfAzimuthFromBearing(double bearing_rad) {
  double az = rad2deg(wrapTo2Pi(-bearing_rad));
  if (az >= 360.0) az -= 360.0;  // rounding at the wrap point
  return az;
}

double AoaRecordingInfo::effectiveCycleIntervalS() const {
  if (cycle_interval_s > 0) return cycle_interval_s;
  return static_cast<double>(schedule.cycleSamples()) / sample_rate_hz;
}

}  // namespace leash::recorded

/// @file
/// Wind with gusts, and the airframe's vibration.
///
/// Wind: a mean wind plus, on each NED axis, a first-order Gauss–Markov gust (the first-order form
/// of the Dryden spectrum, correlation time tau = L/V), sampled exactly at each physics step.
/// Vibration: a small high-frequency rotation of the airframe at the sensor mounts (rotor 1/rev and
/// 2/rev tones plus broadband jitter), a closed-form function of time with seeded phases.
#pragma once

#include <array>
#include <cstdint>

#include "geometry/frames.h"
#include "sim/random.h"

namespace vireo::sim {

struct WindParams {
  geometry::Vec3 mean_ned_mps = geometry::Vec3::Zero();
  double gust_sigma_mps = 0.0;     ///< horizontal gust standard deviation per axis
  double gust_tau_s = 4.0;         ///< correlation time (Dryden L/V)
  double vertical_fraction = 0.5;  ///< vertical gust sigma relative to the horizontal one
};

class Wind {
 public:
  Wind() = default;
  Wind(const WindParams& p, std::uint64_t seed);
  /// Advance by dt_s and return the wind velocity (NED, m/s) of the new instant.
  geometry::Vec3 step(double dt_s);
  geometry::Vec3 value() const;

 private:
  WindParams p_;
  std::array<GaussMarkov, 3> gust_;
};

struct VibrationParams {
  double rotor_hz = 23.0;         ///< main rotor 1/rev (1380 rpm)
  double tone_rad = 0.0006;       ///< 1/rev amplitude per axis (0.034 deg); 2/rev has half
  double broadband_rad = 0.0003;  ///< RMS of the broadband part per axis (30..90 Hz)
};

class Vibration {
 public:
  Vibration() = default;
  Vibration(const VibrationParams& p, std::uint64_t seed);
  /// The small rotation (roll, pitch, yaw jitter, rad) of the sensor mounts at time t_s.
  geometry::Vec3 angles_rad(double t_s) const;
  /// body_R_mount: the rotation the jitter applies.
  geometry::Mat3 rotation(double t_s) const;

 private:
  struct Tone {
    double hz, amplitude, phase;
  };
  VibrationParams p_;
  std::array<std::array<Tone, 10>, 3> tones_{};
};

}  // namespace vireo::sim

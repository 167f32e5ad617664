#include "sim/environment.h"

#include <cmath>

namespace vireo::sim {

Wind::Wind(const WindParams& p, std::uint64_t seed) : p_(p) {
  for (int i = 0; i < 3; ++i) {
    const double sigma = i == 2 ? p.gust_sigma_mps * p.vertical_fraction : p.gust_sigma_mps;
    gust_[i] = GaussMarkov(sigma, p.gust_tau_s, derive_seed(seed, i));
  }
}

geometry::Vec3 Wind::step(double dt_s) {
  for (auto& g : gust_) g.step(dt_s);
  return value();
}

geometry::Vec3 Wind::value() const {
  return p_.mean_ned_mps + geometry::Vec3(gust_[0].value(), gust_[1].value(), gust_[2].value());
}

Vibration::Vibration(const VibrationParams& p, std::uint64_t seed) : p_(p) {
  Rng rng(seed);
  const double two_pi = 2 * geometry::kPi;
  for (auto& axis : tones_) {
    axis[0] = {p.rotor_hz, p.tone_rad, two_pi * rng.uniform()};
    axis[1] = {2 * p.rotor_hz, p.tone_rad / 2, two_pi * rng.uniform()};
    // Eight tones of random frequency in 30..90 Hz: a random-phase multisine, i.e. band-limited
    // noise with the given RMS (each tone contributes a^2/2).
    const double a = p.broadband_rad * std::sqrt(2.0 / 8.0);
    for (int k = 2; k < 10; ++k) axis[k] = {rng.uniform(30, 90), a, two_pi * rng.uniform()};
  }
}

geometry::Vec3 Vibration::angles_rad(double t) const {
  geometry::Vec3 r = geometry::Vec3::Zero();
  for (int i = 0; i < 3; ++i) {
    for (const Tone& tone : tones_[i]) {
      r[i] += tone.amplitude * std::sin(2 * geometry::kPi * tone.hz * t + tone.phase);
    }
  }
  return r;
}

geometry::Mat3 Vibration::rotation(double t) const {
  const geometry::Vec3 a = angles_rad(t);
  return geometry::rotation_from_euler({a.x(), a.y(), a.z()});
}

}  // namespace vireo::sim

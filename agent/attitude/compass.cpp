#include "attitude/compass.h"

#include <opencv2/core.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace vireo::attitude {

namespace {

// Peak of a circular score sequence and its parabolic sub-sample offset.
ShiftMatch peak(const float* c, int w, double norm) {
  int best = 0;
  for (int s = 1; s < w; ++s) {
    if (c[s] > c[best]) best = s;
  }
  const double ym = c[(best + w - 1) % w], y0 = c[best], yp = c[(best + 1) % w];
  const double den = ym - 2 * y0 + yp;
  const double frac = den < 0 ? std::clamp(0.5 * (ym - yp) / den, -0.5, 0.5) : 0.0;
  ShiftMatch m;
  m.peak_col = best;
  double s = best + frac;
  if (s > 0.5 * w) s -= w;
  m.shift_cols = s;
  m.score = norm > 0 ? y0 / norm : 0;
  return m;
}

}  // namespace

cv::Mat panorama_spectrum(const cv::Mat& panorama) {
  cv::Mat f;
  cv::dft(panorama, f, cv::DFT_ROWS);
  return f;
}

ShiftMatch match_spectra(const cv::Mat& spectrum_cur, const cv::Mat& spectrum_key,
                         double energy_cur, double energy_key, double whitening) {
  cv::Mat prod, sum, corr;
  cv::mulSpectrums(spectrum_cur, spectrum_key, prod, cv::DFT_ROWS, true);
  cv::reduce(prod, sum, 0, cv::REDUCE_SUM, CV_32F);
  // c(s) = sum_h sum_j key(h, j) cur(h, j + s)
  cv::idft(sum, corr, cv::DFT_SCALE | cv::DFT_REAL_OUTPUT);
  ShiftMatch m = peak(corr.ptr<float>(0), corr.cols, std::sqrt(energy_cur * energy_key));
  if (whitening <= 0) return m;
  // Whitened: the peak from the spectrum divided by |.|^whitening (CCS packing: re0, (re, im)
  // pairs, re_{W/2} last for even W); the score stays the plain correlation at that shift.
  float* s = sum.ptr<float>(0);
  const int w = sum.cols;
  auto scale = [whitening](float& re, float* im) {
    const double mag = std::hypot(re, im ? *im : 0.0f);
    const float k = mag > 1e-12 ? static_cast<float>(std::pow(mag, -whitening)) : 0.0f;
    re *= k;
    if (im) *im *= k;
  };
  scale(s[0], nullptr);
  for (int k = 1; k + 1 < w; k += 2) scale(s[k], &s[k + 1]);
  if (w % 2 == 0) scale(s[w - 1], nullptr);
  cv::Mat white;
  cv::idft(sum, white, cv::DFT_SCALE | cv::DFT_REAL_OUTPUT);
  const ShiftMatch wm = peak(white.ptr<float>(0), w, 1);
  m.shift_cols = wm.shift_cols;
  m.peak_col = wm.peak_col;
  m.score = corr.at<float>(0, wm.peak_col) / std::sqrt(energy_cur * energy_key);
  return m;
}

ShiftMatch match_shift_fft(const cv::Mat& cur, const cv::Mat& key) {
  return match_spectra(panorama_spectrum(cur), panorama_spectrum(key),
                       cv::norm(cur, cv::NORM_L2SQR), cv::norm(key, cv::NORM_L2SQR));
}

ShiftMatch match_shift_brute(const cv::Mat& cur, const cv::Mat& key) {
  const int h = cur.rows, w = cur.cols;
  std::vector<double> ssd(w, 0);
  for (int s = 0; s < w; ++s) {
    double acc = 0;
    for (int i = 0; i < h; ++i) {
      const float* a = cur.ptr<float>(i);
      const float* b = key.ptr<float>(i);
      for (int j = 0; j < w; ++j) {
        const int js = j + s < w ? j + s : j + s - w;
        const double d = a[js] - b[j];
        acc += d * d;
      }
    }
    ssd[s] = acc;
  }
  // Least SSD = largest correlation: c(s) = (E_cur + E_key - ssd(s)) / 2.
  const double ec = cv::norm(cur, cv::NORM_L2SQR), ek = cv::norm(key, cv::NORM_L2SQR);
  std::vector<float> c(w);
  for (int s = 0; s < w; ++s) c[s] = static_cast<float>(0.5 * (ec + ek - ssd[s]));
  return peak(c.data(), w, std::sqrt(ec * ek));
}

double prepare_panorama(cv::Mat& panorama, const cv::Mat& usable, double highpass_sigma_cols) {
  const int w = panorama.cols;
  // A box of the Gaussian's variance ((2r+1)^2 / 12 = sigma^2): O(W) per row by prefix sums.
  const int r =
      highpass_sigma_cols > 0
          ? std::clamp(static_cast<int>(std::lround(1.732 * highpass_sigma_cols)), 1, w / 2 - 1)
          : 0;
  std::vector<double> cv(2 * w + 1), cn(2 * w + 1);
  double energy = 0;
  for (int i = 0; i < panorama.rows; ++i) {
    float* p = panorama.ptr<float>(i);
    const std::uint8_t* u = usable.ptr<std::uint8_t>(i);
    // Prefix sums over two turns of the circle, usable samples only (normalised convolution).
    cv[0] = cn[0] = 0;
    for (int k = 0; k < 2 * w; ++k) {
      const int j = k < w ? k : k - w;
      cv[k + 1] = cv[k] + (u[j] ? p[j] : 0.0);
      cn[k + 1] = cn[k] + (u[j] ? 1 : 0);
    }
    const double row_mean = cn[w] > 0 ? cv[w] / cn[w] : 0;
    for (int j = 0; j < w; ++j) {
      if (!u[j]) {
        p[j] = 0;
        continue;
      }
      double mean = row_mean;
      if (r > 0) {
        // Window [j - r, j + r] shifted by one turn so both ends index the doubled sums.
        const int a = j - r + w, b = j + r + w + 1;
        const int a2 = a >= w ? a - w : a, b2 = b - (a >= w ? w : 0);
        const double n = cn[b2] - cn[a2];
        if (n > 0) mean = (cv[b2] - cv[a2]) / n;
      }
      p[j] = static_cast<float>(p[j] - mean);
      energy += static_cast<double>(p[j]) * p[j];
    }
  }
  return energy;
}

VisualCompass::VisualCompass(const camera::OmniCamera& camera, const geometry::Pose& body_T_camera,
                             const cv::Mat& mask, const CompassConfig& config)
    : sampler_(camera, body_T_camera, mask, config.panorama), config_(config), camera_(camera) {}

void VisualCompass::reset() {
  has_key_ = false;
  has_prev_ = false;
  switches_ = 0;
  last_yaw_rad_ = 0;
  key_yaw_rad_ = 0;
}

CompassEstimate VisualCompass::update(const cv::Mat& bgr,
                                      const std::optional<geometry::EulerZyx>& roll_pitch) {
  CompassEstimate out;
  out.keyframe_switches = switches_;
  char buf[160];
  if (!sampler_.setup_error().empty()) {
    out.reason = sampler_.setup_error();
    return out;
  }
  if (bgr.type() != CV_8UC3 || bgr.cols != camera_.width || bgr.rows != camera_.height) {
    out.reason = "image: expected " + std::to_string(camera_.width) + "x" +
                 std::to_string(camera_.height) + " BGR";
    return out;
  }
  if (roll_pitch && std::isfinite(roll_pitch->roll_rad) && std::isfinite(roll_pitch->pitch_rad))
    level_ = *roll_pitch;
  const double roll = config_.level ? level_.roll_rad : 0,
               pitch = config_.level ? level_.pitch_rad : 0;
  const int n = sampler_.sample(bgr, roll, pitch, pano_, usable_);
  const int total = pano_.rows * pano_.cols;
  if (n < config_.min_usable_fraction * total) {
    std::snprintf(buf, sizeof buf, "compass: %.0f%% of the panorama usable, need %.0f%%",
                  100.0 * n / total, 100 * config_.min_usable_fraction);
    out.reason = buf;
    return out;
  }
  const double energy = prepare_panorama(pano_, usable_, config_.highpass_sigma_cols);
  const double rms = std::sqrt(energy / n);
  if (!(rms >= config_.min_rms_grey)) {
    std::snprintf(buf, sizeof buf, "compass: no texture (RMS %.2f grey < %.2f)", rms,
                  config_.min_rms_grey);
    out.reason = buf;
    return out;
  }
  spectrum_ = panorama_spectrum(pano_);
  if (!has_key_) {
    has_key_ = true;
    pano_.copyTo(key_pano_);
    spectrum_.copyTo(key_spectrum_);
    key_energy_ = energy;
    key_yaw_rad_ = last_yaw_rad_ = 0;
    key_ref_score_ = 0;
    spectrum_.copyTo(prev_spectrum_);
    prev_energy_ = energy;
    has_prev_ = true;
    out.valid = true;
    out.score = 1;
    return out;
  }
  ShiftMatch m = match_spectra(spectrum_, key_spectrum_, energy, key_energy_, config_.whitening);
  double ref_yaw = key_yaw_rad_;
  bool rekey = false;
  if (m.score < config_.min_score && has_prev_) {
    // The keyframe no longer matches: bridge from the previous frame, which becomes the key.
    const ShiftMatch p =
        match_spectra(spectrum_, prev_spectrum_, energy, prev_energy_, config_.whitening);
    if (p.score >= config_.min_score) {
      m = p;
      ref_yaw = last_yaw_rad_;
      rekey = true;
    }
  }
  out.score = m.score;
  out.shift_cols = m.shift_cols;
  if (m.score < config_.min_score) {
    std::snprintf(buf, sizeof buf, "compass: match score %.2f < %.2f", m.score, config_.min_score);
    out.reason = buf;
    has_prev_ = false;
    return out;
  }
  const double dyaw = -m.shift_cols * 2 * M_PI / pano_.cols;
  const double yaw = geometry::unwrap_near(ref_yaw + dyaw, last_yaw_rad_);
  const double from_key = yaw - key_yaw_rad_;
  last_yaw_rad_ = yaw;
  out.valid = true;
  out.yaw_rad = yaw;
  if (!rekey && key_ref_score_ <= 0) key_ref_score_ = m.score;
  if (rekey || m.score < config_.keyframe_score_ratio * key_ref_score_ ||
      std::abs(from_key) > geometry::rad(config_.keyframe_angle_deg)) {
    pano_.copyTo(key_pano_);
    spectrum_.copyTo(key_spectrum_);
    key_energy_ = energy;
    key_yaw_rad_ = yaw;
    key_ref_score_ = 0;
    out.keyframe_switches = ++switches_;
  }
  spectrum_.copyTo(prev_spectrum_);
  prev_energy_ = energy;
  has_prev_ = true;
  return out;
}

}  // namespace vireo::attitude

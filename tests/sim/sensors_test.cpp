// Sensor models with numbers: noise statistics, bias drift, latency, GPS, servos, the pan-tilt
// kinematics, the random generator and the targets.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "sim/environment.h"
#include "sim/random.h"
#include "sim/sensors.h"
#include "sim/targets.h"

namespace vireo::sim {

using sensor::GpsSample;
using sensor::StateSample;
namespace {

using geometry::deg;
using geometry::rad;

struct Stats {
  double mean = 0, sd = 0;
};
Stats stats(const std::vector<double>& v) {
  Stats s;
  for (double x : v) s.mean += x;
  s.mean /= v.size();
  for (double x : v) s.sd += (x - s.mean) * (x - s.mean);
  s.sd = std::sqrt(s.sd / (v.size() - 1));
  return s;
}

TEST(Rng, NormalHasUnitVarianceAndIsDeterministic) {
  Rng a(1), b(1);
  std::vector<double> v;
  for (int i = 0; i < 200000; ++i) {
    const double x = a.normal();
    ASSERT_EQ(x, b.normal());
    v.push_back(x);
  }
  const Stats s = stats(v);
  EXPECT_NEAR(s.mean, 0, 0.01);
  EXPECT_NEAR(s.sd, 1, 0.01);
  // Golden values: the stream must not change between platforms or releases (datasets depend on
  // it).
  Rng g(12345);
  EXPECT_EQ(g.next_u64(), 3238892367291484634ull);
  EXPECT_EQ(g.next_u64(), 15446493550521010335ull);
  EXPECT_DOUBLE_EQ(g.normal(), -0.82533485899100756);
  EXPECT_EQ(derive_seed(1, 2), 3534390534000189785ull);
  EXPECT_NE(derive_seed(1, 2), derive_seed(2, 1));
}

TEST(GaussMarkov, HasTheStationarySigmaAndCorrelationTime) {
  GaussMarkov g(2.0, 5.0, 9);
  const double dt = 0.05;
  std::vector<double> x;
  for (int i = 0; i < 400000; ++i) x.push_back(g.step(dt));
  const Stats s = stats(x);
  EXPECT_NEAR(s.sd, 2.0, 0.1);
  EXPECT_NEAR(s.mean, 0, 0.15);
  // Autocorrelation at lag tau: 1/e.
  const int lag = static_cast<int>(5.0 / dt);
  double c = 0;
  for (std::size_t i = 0; i + lag < x.size(); ++i) c += (x[i] - s.mean) * (x[i + lag] - s.mean);
  c /= (x.size() - lag) * s.sd * s.sd;
  EXPECT_NEAR(c, std::exp(-1.0), 0.05);
}

TEST(Wind, GustsHaveTheConfiguredSpreadAroundTheMean) {
  WindParams p;
  p.mean_ned_mps = geometry::Vec3(3, -1, 0);
  p.gust_sigma_mps = 1.2;
  p.gust_tau_s = 2.0;
  Wind w(p, 4);
  std::vector<double> n, d;
  for (int i = 0; i < 200000; ++i) {
    const auto v = w.step(0.01);
    n.push_back(v.x());
    d.push_back(v.z());
  }
  EXPECT_NEAR(stats(n).mean, 3, 0.15);
  EXPECT_NEAR(stats(n).sd, 1.2, 0.1);
  EXPECT_NEAR(stats(d).sd, 0.6, 0.05);
}

TEST(Vibration, IsSmallHighFrequencyAndHasTheConfiguredRms) {
  VibrationParams p;
  Vibration v(p, 3);
  std::vector<double> roll;
  double max_abs = 0;
  for (int i = 0; i < 100000; ++i) {
    const double a = v.angles_rad(i * 1e-4).x();
    roll.push_back(a);
    max_abs = std::max(max_abs, std::abs(a));
  }
  const double expected_rms = std::sqrt(p.tone_rad * p.tone_rad / 2 + p.tone_rad * p.tone_rad / 8 +
                                        p.broadband_rad * p.broadband_rad);
  EXPECT_NEAR(stats(roll).sd, expected_rms, 0.2 * expected_rms);
  EXPECT_LT(deg(max_abs), 0.15);
  // High-frequency: the mean over one rotor revolution is near zero.
  double mean = 0;
  for (int i = 0; i < 1000; ++i) mean += v.angles_rad(i / (1000 * p.rotor_hz)).x();
  EXPECT_LT(std::abs(mean / 1000), 0.3 * expected_rms);
}

StateSample level_truth(double yaw) {
  StateSample t;
  t.world_p_m = geometry::Vec3(10, 20, -30);
  t.world_q_body = geometry::Quat(geometry::rotation_from_euler({rad(5), rad(-3), yaw}));
  t.world_v_mps = geometry::Vec3(1, 2, 0);
  return t;
}

TEST(OnboardEstimator, ErrorsHaveTheConfiguredNoiseAndDrift) {
  OnboardParams p;
  ImuBiases biases(ImuBiasParams{}, 1);
  const double dt = 1.0 / p.rate_hz;
  // Over many independent runs, the error at one instant has sigma sqrt(noise^2 + bias^2);
  // within one run the white part shows in sample-to-sample differences.
  std::vector<double> roll_err, yaw_err, roll_diff, pos_err;
  for (int run = 0; run < 300; ++run) {
    OnboardEstimator est(p, derive_seed(77, run));
    double prev = 0;
    for (int k = 0; k < 200; ++k) {
      const StateSample truth = level_truth(0.5);
      const StateSample s = est.estimate(truth, biases, k * 10'000'000, dt);
      const auto e = geometry::euler_from_rotation(s.world_q_body.toRotationMatrix());
      const double re = e.roll_rad - rad(5);
      if (k > 0) roll_diff.push_back(re - prev);
      prev = re;
      if (k == 199) {
        roll_err.push_back(re);
        yaw_err.push_back(geometry::wrap_pi(e.yaw_rad - 0.5));
        pos_err.push_back(s.world_p_m.x() - truth.world_p_m.x());
      }
    }
  }
  const double roll_total = std::hypot(p.roll_pitch_noise_rad, p.roll_pitch_bias_rad);
  EXPECT_NEAR(stats(roll_err).sd, roll_total, 0.15 * roll_total);
  EXPECT_NEAR(stats(yaw_err).sd, std::hypot(p.yaw_noise_rad, p.yaw_bias_rad),
              0.15 * p.yaw_bias_rad);
  // Differences of consecutive samples: sqrt(2) * white sigma (the drift barely moves in 10 ms).
  EXPECT_NEAR(stats(roll_diff).sd, std::sqrt(2.0) * p.roll_pitch_noise_rad,
              0.05 * p.roll_pitch_noise_rad);
  EXPECT_NEAR(stats(pos_err).sd, std::hypot(p.position_noise_m, p.position_bias_m), 0.1);
}

TEST(Gps, HasTheConfiguredNoise) {
  GpsParams p;
  std::vector<double> n, d, step;
  for (int run = 0; run < 400; ++run) {
    Gps g(p, derive_seed(5, run));
    double prev = 0;
    for (int k = 0; k < 50; ++k) {
      const GpsSample s = g.measure(level_truth(0), 1.0 / p.rate_hz);
      if (k > 0) step.push_back(s.world_p_m.x() - prev);
      prev = s.world_p_m.x();
      if (k == 49) {
        n.push_back(s.world_p_m.x() - 10);
        d.push_back(s.world_p_m.z() + 30);
      }
    }
  }
  EXPECT_NEAR(stats(n).sd, std::hypot(p.horizontal_noise_m, p.horizontal_bias_m), 0.1);
  EXPECT_NEAR(stats(d).sd, std::hypot(p.vertical_noise_m, p.vertical_bias_m), 0.2);
  EXPECT_NEAR(stats(step).sd, std::sqrt(2.0) * p.horizontal_noise_m, 0.03);
}

TEST(Servo, CommandScaleCoversTheDocumentedRange) {
  const ServoParams pan = PanTiltParams{}.pan;
  const ServoParams tilt = PanTiltParams{}.tilt;
  EXPECT_DOUBLE_EQ(servo_angle_from_command(pan, 0), -geometry::kPi / 2);
  EXPECT_DOUBLE_EQ(servo_angle_from_command(pan, 255), geometry::kPi / 2);
  EXPECT_NEAR(servo_angle_from_command(pan, 127.5), 0, 1e-15);
  EXPECT_DOUBLE_EQ(servo_angle_from_command(tilt, 0), rad(-30));
  EXPECT_DOUBLE_EQ(servo_angle_from_command(tilt, 255), rad(90));
  EXPECT_NEAR(deg(servo_angle_from_command(tilt, PanTiltParams{}.initial_tilt_cmd)), 45, 1e-9);
  EXPECT_DOUBLE_EQ(servo_angle_from_command(pan, 400), geometry::kPi / 2);  // clamped
  EXPECT_NEAR(servo_command_from_angle(pan, servo_angle_from_command(pan, 42.5)), 42.5, 1e-12);
}

TEST(Servo, LargeStepsAreRateLimitedThenSettleWithTheLag) {
  ServoParams p;
  p.max_rate_radps = rad(120);
  p.lag_s = 0.08;
  Servo s(p, 127.5);
  s.command(255);  // 0 -> 90 deg
  const double dt = 0.0025;
  double max_rate = 0, prev = s.angle_rad();
  double t_at_80 = -1;
  for (int k = 1; k <= 800; ++k) {
    s.step(dt);
    max_rate = std::max(max_rate, (s.angle_rad() - prev) / dt);
    prev = s.angle_rad();
    if (t_at_80 < 0 && deg(s.angle_rad()) >= 80) t_at_80 = k * dt;
  }
  EXPECT_NEAR(deg(max_rate), 120, 1e-6);  // saturates at the limit, never above
  // Rate-limited until the lag's own speed drops below the limit (at 120 deg/s * 0.08 s = 9.6 deg
  // from the target): 80.4 deg at 0.67 s, then exponential.
  EXPECT_NEAR(t_at_80, 80.4 / 120.0, 0.02);
  EXPECT_NEAR(deg(s.angle_rad()), 90, 1e-3);
  EXPECT_EQ(s.command_value(), 255);
  s.command(std::nan(""));
  EXPECT_EQ(s.command_value(), 255);
  s.command(-10);
  EXPECT_EQ(s.command_value(), 0);
}

TEST(Servo, SmallStepsFollowAFirstOrderLag) {
  ServoParams p;
  p.lag_s = 0.08;
  Servo s(p, 127.5);
  const double target = servo_angle_from_command(p, 130);  // 1.76 deg: below the rate limit
  s.command(130);
  const double dt = 0.0025;
  for (int k = 0; k < 32; ++k) s.step(dt);  // one time constant
  EXPECT_NEAR(s.angle_rad() / target, 1 - std::exp(-1.0), 1e-9);
}

TEST(PanTilt, KinematicsPointTheCameraWhereTheServosSay) {
  PanTiltParams p;
  const auto z_axis = [&](double pan, double tilt) {
    return pantilt_body_T_camera(p, pan, tilt).rotation().col(2).eval();
  };
  EXPECT_TRUE(z_axis(0, 0).isApprox(geometry::Vec3::UnitX(), 1e-12));          // ahead
  EXPECT_TRUE(z_axis(0, rad(90)).isApprox(geometry::Vec3::UnitZ(), 1e-12));    // down
  EXPECT_TRUE(z_axis(rad(90), 0).isApprox(geometry::Vec3::UnitY(), 1e-12));    // right
  EXPECT_TRUE(z_axis(rad(-90), 0).isApprox(-geometry::Vec3::UnitY(), 1e-12));  // left
  const geometry::Vec3 d = z_axis(0, rad(45));
  EXPECT_NEAR(deg(std::atan2(d.z(), d.x())), 45, 1e-9);  // 45 deg below the nose
  // The image's x axis stays horizontal (right) whatever the tilt at pan 0; y points down-ish.
  const geometry::Mat3 R = pantilt_body_T_camera(p, 0, rad(30)).rotation();
  EXPECT_TRUE(R.col(0).isApprox(geometry::Vec3::UnitY(), 1e-12));
  EXPECT_GT(R.col(1).z(), 0);
  EXPECT_NEAR(R.determinant(), 1, 1e-12);
  // Camera centre: mount + offset along the line of sight.
  const geometry::Vec3 c = pantilt_body_T_camera(p, 0, rad(90)).translation();
  EXPECT_TRUE(c.isApprox(p.body_t_platform_m + geometry::Vec3(0, 0, p.camera_offset_m), 1e-12));
}

TEST(VanPath, DrivesAtTheConfiguredSpeedWithContinuousHeading) {
  TargetSpec van;
  van.kind = TargetKind::van;
  van.path_m = {{0, 0, 0}, {40, 0, 0}, {40, 30, 0}, {0, 30, 0}};
  van.speed_mps = 5;
  Targets t({van});
  const double dt = 0.05;
  double dist = 0, max_yaw_step = 0;
  TargetState prev = t.at(0)[0];
  for (int k = 1; k <= 400; ++k) {
    const TargetState s = t.at(k * dt)[0];
    dist += (s.world_p_m - prev.world_p_m).norm();
    max_yaw_step = std::max(max_yaw_step, std::abs(geometry::wrap_pi(s.yaw_rad - prev.yaw_rad)));
    EXPECT_EQ(s.world_p_m.z(), 0);
    prev = s;
  }
  EXPECT_NEAR(dist, 5 * 400 * dt, 0.5);
  EXPECT_LT(deg(max_yaw_step), 6);  // round corners: at most a few degrees per 50 ms
  // Closed: after one lap it is back.
  VanPath path(van.path_m, true);
  EXPECT_TRUE(path.at(0).world_p_m.isApprox(path.at(path.length_m()).world_p_m, 1e-6));
  // Arc length 0 is where the 6 m arc around the first point ends, on the first side.
  EXPECT_NEAR(path.at(0).world_p_m.x(), 6, 1e-9);
  EXPECT_NEAR(path.at(0).world_p_m.y(), 0, 1e-9);
  EXPECT_NEAR(path.length_m(), 2 * (40 + 30) - 4 * 12 + 4 * (geometry::kPi / 2) * 6, 0.05);
}

TEST(Targets, MarksStayPutOnTheGround) {
  TargetSpec mark;
  mark.world_p_m = {12, -4, 0};
  mark.yaw_rad = 0.3;
  Targets t({mark});
  const TargetState a = t.at(0)[0], b = t.at(100)[0];
  EXPECT_EQ(a.world_p_m, b.world_p_m);
  EXPECT_EQ(a.kind, TargetKind::ground_mark);
  EXPECT_DOUBLE_EQ(a.yaw_rad, 0.3);
}

}  // namespace
}  // namespace vireo::sim

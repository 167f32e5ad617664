# The manual flight of manual.yaml under real camera conditions (issue 19): every camera with
# auto-exposure (its lag and overshoot) and swings of up to +-25 % from frame to frame, motion
# blur over a 5 ms exposure (the roll doublets and yaw turns smear the omni ring by up to
# 2.2 px, the tracking image by up to 7 px), vignetting,
# read and shot noise; the stereo pair 12 % apart in gain; the omni and tracking video through a
# JPEG-like link at quality 85. Format and models: docs/simulator.md, "Camera effects".
name: manual-real
description: manual under real camera conditions (auto-exposure and swings, motion blur, vignetting, noise, gains, JPEG link)
seed: 1
duration_s: 60

world:
  cloud_cover: 0.25
  sun_elevation_deg: 45
  sun_azimuth_deg: 135
  hills_max_elevation_deg: 0.25
  haze_distance_m: 3000

wind:
  mean_ned_mps: [1.5, 0.5, 0]
  gust_sigma_mps: 0.8
  gust_tau_s: 4

vehicle:
  position_ned_m: [0, 0, -20]
  yaw_deg: 0

pilot:
  mode: manual
  roll_amplitude_deg: 25
  pitch_amplitude_deg: 15
  yaw_turn_rate_dps: 60

pantilt:
  pan_cmd: 127.5     # straight ahead
  tilt_cmd: 159.375  # 45 deg down

targets:
  - kind: ground_mark
    position_ned_m: [20, 0]

cameras:
  # Auto-exposure aims at mid-grey as a real camera's loop does: 100 for the pinholes (the ground
  # is ~40-50 grey levels at the nominal exposure, so they run at ~2-2.5x), 120 for the omni ring
  # (its mean at the nominal exposure: sky and ground); lag and overshoot on every change.
  cam_omni:
    rate_hz: 15
    exposure_s: 0.005
    auto_exposure: {target: 120, loop_gain: 0.4, delay_frames: 1}
    exposure_swing: {amplitude: 0.25}
    vignetting: {model: polynomial, k2: -0.3}  # 0.90 at the ring's rim
    noise_sigma: 4
    shot_noise_gain: 0.2
    jpeg_quality: 85
  cam_left:
    rate_hz: 15
    exposure_s: 0.005
    auto_exposure: {target: 100, loop_gain: 0.4, delay_frames: 1}
    exposure_swing: {amplitude: 0.25}
    vignetting: {model: cos4, strength: 0.5}
    noise_sigma: 4
    shot_noise_gain: 0.2
  cam_right:
    rate_hz: 15
    exposure_from: cam_left
    gain: 0.88
    exposure_s: 0.005
    vignetting: {model: cos4, strength: 0.5}
    noise_sigma: 4
    shot_noise_gain: 0.2
  cam_track:
    rate_hz: 30
    exposure_s: 0.005
    auto_exposure: {target: 100, loop_gain: 0.4, delay_frames: 1}
    exposure_swing: {amplitude: 0.25}
    vignetting: {model: cos4, strength: 0.5}
    noise_sigma: 4
    shot_noise_gain: 0.2
    jpeg_quality: 85

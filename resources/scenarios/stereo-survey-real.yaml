# The stereo survey of stereo-survey.yaml under the conditions a real pair gives (issue 19):
# auto-exposure with its lag and overshoot plus swings of up to +-25 % from frame to frame (shared
# by the pair, as a hardware-synchronised pair shares them), motion blur from the camera's own
# motion over a 5 ms exposure (up to 2.4 px on the low legs), vignetting, sensor noise of
# sigma 6 grey levels at the frames' mean of 100 (read 4 plus shot), and a right camera 12 % darker
# than the left. Format and models: docs/simulator.md, "Camera effects".
name: stereo-survey-real
description: stereo-survey under real camera conditions (auto-exposure and swings, motion blur, vignetting, noise, right camera 12 % darker)
seed: 1
duration_s: 60

world:
  cloud_cover: 0.2
  sun_elevation_deg: 55
  sun_azimuth_deg: 120
  ground_texture_scale: 1.0

wind:
  mean_ned_mps: [0.8, 0.3, 0]
  gust_sigma_mps: 0.4

vehicle:
  position_ned_m: [0, 0, -1.5]
  yaw_deg: 0

pilot:
  mode: waypoints
  acceptance_radius_m: 0.6
  waypoints:
    - {position_ned_m: [10, 0, -3], speed_mps: 1.5, hold_s: 1}
    - {position_ned_m: [10, 5, -3], speed_mps: 1.5, hold_s: 1, yaw_deg: 90}
    - {position_ned_m: [0, 5, -6], speed_mps: 1.5, hold_s: 1, yaw_deg: 180}
    - {position_ned_m: [0, 10, -9], speed_mps: 1.5, hold_s: 1, yaw_deg: 90}
    - {position_ned_m: [10, 10, -6], speed_mps: 1.5, hold_s: 1, yaw_deg: 0}
    - {position_ned_m: [12, 2, -2], speed_mps: 1.5, hold_s: 0}

cameras:
  stereo_baseline_m: 0.10
  cam_left:
    rate_hz: 15
    exposure_s: 0.005                # motion blur over the exposure (up to 2.4 px)
    # Mid-grey, as a real camera's loop aims: the ground is ~31 grey levels at the nominal
    # exposure, so the loop runs at ~3x (lag and a 6 % overshoot on every change of scene).
    auto_exposure: {target: 100, loop_gain: 0.4, delay_frames: 1}
    exposure_swing: {amplitude: 0.25}  # each frame within +-25 % of the loop's exposure
    vignetting: {model: cos4, strength: 0.5}
    noise_sigma: 4                   # read noise, grey levels
    shot_noise_gain: 0.2             # shot noise: variance 0.2 x grey level (sigma 6 at 100)
  cam_right:
    rate_hz: 15
    exposure_from: cam_left          # the pair shares exposure and swings
    gain: 0.88                       # 12 % darker than the left
    exposure_s: 0.005
    vignetting: {model: cos4, strength: 0.5}
    noise_sigma: 4
    shot_noise_gain: 0.2

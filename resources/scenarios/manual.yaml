# Hand-flown flight with strong movements, as in the paper's manual flight (§3.5): roll doublets
# to +-25 deg, pitch doublets to +-15 deg, full yaw turns and circling stick, with short
# recoveries toward the take-off point. A ground mark ahead for the tracking camera.
# Format: docs/simulator.md.
name: manual
description: hand-flown strong movements at 20 m (roll +-25, pitch +-15, full yaw turns)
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
  cam_omni: {rate_hz: 15}
  cam_left: {rate_hz: 15}
  cam_right: {rate_hz: 15}
  cam_track: {rate_hz: 30}

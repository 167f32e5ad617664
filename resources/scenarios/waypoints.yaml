# Autonomous flight along a rectangle of waypoints at 15 m, facing the direction of travel, with
# a hold at each corner (the paper's autonomous trajectory flights).
name: waypoints
description: autonomous 40 x 30 m rectangle at 15 m, 3 m/s, holds at the corners
seed: 1
duration_s: 120

world:
  cloud_cover: 0.35
  sun_elevation_deg: 35
  sun_azimuth_deg: 200

wind:
  mean_ned_mps: [2, -1, 0]
  gust_sigma_mps: 1.0

vehicle:
  position_ned_m: [0, 0, -15]
  yaw_deg: 0

pilot:
  mode: waypoints
  loop: true
  acceptance_radius_m: 1.0
  waypoints:
    - {position_ned_m: [40, 0, -15], speed_mps: 3, hold_s: 2}
    - {position_ned_m: [40, 30, -15], speed_mps: 3, hold_s: 2}
    - {position_ned_m: [0, 30, -15], speed_mps: 3, hold_s: 2}
    - {position_ned_m: [0, 0, -15], speed_mps: 3, hold_s: 2}

pantilt:
  tilt_cmd: 159.375

targets:
  - kind: ground_mark
    position_ned_m: [20, 15]

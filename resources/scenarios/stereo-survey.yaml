# A 60 s survey at 1.5 to 9 m above the ground for the down-looking stereo pair (paper §4.3): climbs
# in steps while flying a lawnmower pattern at 1.5 m/s, so height, x, y and yaw all change.
name: stereo-survey
description: lawnmower survey stepping between 1.5 and 9 m above the ground, 1.5 m/s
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
  cam_left: {rate_hz: 15}
  cam_right: {rate_hz: 15}

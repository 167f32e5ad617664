# A van drives a 60 x 40 m loop at 4 m/s while the vehicle hovers at 25 m near its centre
# (the paper's van tracking, §5.4). The tracking controllers steer the pan-tilt and the heading.
name: track-van
description: hover at 25 m over a van driving a 60 x 40 m loop at 4 m/s
seed: 1
duration_s: 180

world:
  cloud_cover: 0.3
  sun_elevation_deg: 40
  sun_azimuth_deg: 160

wind:
  mean_ned_mps: [1.5, -0.5, 0]
  gust_sigma_mps: 0.8

vehicle:
  position_ned_m: [0, 0, -25]
  yaw_deg: 0

pilot:
  mode: hover

pantilt:
  pan_cmd: 127.5
  tilt_cmd: 175      # 52 deg down: the van starts ahead of the vehicle

targets:
  - kind: van
    path_ned_m: [[20, -30], [20, 30], [-20, 30], [-20, -30]]
    closed: true
    speed_mps: 4
    start_offset_m: 24   # mid-way along the first side (corners are 6 m arcs): straight ahead

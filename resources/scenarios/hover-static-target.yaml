# Hover at 15 m in light gusts with a ground mark 15 m ahead: the tracking camera, tilted 45 deg
# down, sees it near the image centre (the paper's static-mark tracking tests, §5.4).
name: hover-static-target
description: hover at 15 m, ground mark 15 m ahead in the tracking camera
seed: 1
duration_s: 60

world:
  cloud_cover: 0.2
  sun_elevation_deg: 50
  sun_azimuth_deg: 100

wind:
  mean_ned_mps: [1, 1, 0]
  gust_sigma_mps: 0.6

vehicle:
  position_ned_m: [0, 0, -15]
  yaw_deg: 0

pilot:
  mode: hover

pantilt:
  pan_cmd: 127.5
  tilt_cmd: 159.375  # 45 deg down

targets:
  - kind: ground_mark
    position_ned_m: [15, 0]

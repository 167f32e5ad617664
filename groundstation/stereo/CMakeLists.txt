# The stereo panel (issue 5, "In the ground station"): stereo height, x, y and yaw against the
# onboard state and the truth, and the error table of the paper's Table 2.
vireo_library(gsstereo
  SOURCES stereo_panel.cpp stereo_reference.cpp stereo_table.cpp
  DEPS vireo::gscharts Qt6::Widgets Qt6::Charts)

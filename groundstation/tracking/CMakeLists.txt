# The tracking camera in the ground station: drag-to-select on the live picture, the tracked box
# overlay, and the tracking dock (status, release, heading switch, error and controller charts).
vireo_library(gstracking
  SOURCES metatypes.cpp selection.cpp template_selector.cpp tracking_commands.cpp
          tracking_overlay.cpp tracking_panel.cpp tracking_state_ring.cpp
  DEPS vireo::gslive vireo::gscharts vireo::protocol Qt6::Widgets Qt6::Charts)

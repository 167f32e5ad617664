vireo_library(gslive
  SOURCES frame_mapping.cpp frame_overlay.cpp live_panel.cpp thumbnail_controls.cpp
          thumbnail_view.cpp video_status.cpp
  DEPS vireo::gslink Qt6::Widgets)

vireo_library(gsattitude
  SOURCES attitude_panel.cpp attitude_table.cpp estimate_ring.cpp skyline_overlay.cpp
  DEPS vireo::gslive vireo::gscharts Qt6::Widgets Qt6::Charts)

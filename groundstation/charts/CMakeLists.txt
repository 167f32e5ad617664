vireo_library(gscharts
  SOURCES charts_view.cpp error_stats.cpp rolling_series.cpp time_chart.cpp
  DEPS vireo::protocol Qt6::Widgets Qt6::Charts)

vireo_library(gslink
  SOURCES command_text.cpp link_target.cpp link_worker.cpp metatypes.cpp thumbnail_frame.cpp
  DEPS vireo::link Qt6::Gui)

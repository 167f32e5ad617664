# The fuzzy controller tuner's views: a controller's output surface over two inputs (surface.h,
# pure) and its heat map with the live operating point (surface_view.h).
vireo_library(gsfuzzyview
  SOURCES surface.cpp surface_view.cpp
  DEPS vireo::fuzzy Qt6::Widgets)

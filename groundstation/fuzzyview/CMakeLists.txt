# Fuzzy controllers drawn and edited in the ground station, on top of the shared fuzzy engine: a
# variable's membership curves with draggable vertices, sector and plateaus (variable_view), a
# controller's output surface over two inputs (surface.h, pure) and its heat map with the live
# operating point (surface_view.h).
vireo_library(gsfuzzyview
  SOURCES surface.cpp surface_view.cpp variable_edit.cpp variable_view.cpp
          variable_view_paint.cpp
  DEPS vireo::fuzzy Qt6::Widgets)

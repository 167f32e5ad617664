# Fuzzy controllers drawn and edited in the ground station: a variable's membership curves with
# draggable vertices, sector and plateaus (variable_view), on top of the shared fuzzy engine.
vireo_library(gsfuzzyview
  SOURCES variable_edit.cpp variable_view.cpp variable_view_paint.cpp
  DEPS vireo::fuzzy Qt6::Widgets)

vireo_library(gsapp
  SOURCES connection_dialog.cpp event_log.cpp link_panel.cpp link_state.cpp main_window.cpp
          options.cpp settings.cpp vehicle_view.cpp
  DEPS vireo::gslink vireo::gslive vireo::gscharts vireo::gsattitude vireo::gsstereo
       vireo::gstracking vireo::gstuning vireo::gsrecording Qt6::Widgets
  PRIVATE_DEPS CLI11::CLI11)

vireo_library(link
  SOURCES link.cpp
  DEPS vireo::protocol vireo::transport)

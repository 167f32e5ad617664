# Servoing: the three fuzzy controllers and their live tuning (issues 6 and 7).
find_package(OpenSSL REQUIRED)
vireo_library(control
  SOURCES controller_set.cpp probation.cpp servoing.cpp
  DEPS vireo::fuzzy vireo::base vireo::geometry
  PRIVATE_DEPS vireo::fuzzy_io OpenSSL::Crypto)

vireo_library(transport
  SOURCES endpoint.cpp fault_injector.cpp in_process.cpp udp.cpp
  DEPS vireo::protocol Boost::headers Threads::Threads
  PRIVATE_DEPS vireo::text)

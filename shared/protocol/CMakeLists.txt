vireo_library(protocol
  SOURCES auth.cpp chunking.cpp codec.cpp commands.cpp frame.cpp replay.cpp stats.cpp
          thumbnail.cpp controller_file.cpp
  DEPS vireo::base
  PRIVATE_DEPS OpenSSL::Crypto)

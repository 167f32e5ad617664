# Vocabulary types every library uses (Result); header-only, no dependencies.
add_library(vireo_base INTERFACE)
add_library(vireo::base ALIAS vireo_base)
target_include_directories(vireo_base INTERFACE "${CMAKE_CURRENT_SOURCE_DIR}/..")

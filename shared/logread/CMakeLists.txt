# Reading flight logs for people and scripts (vireo-log): summary, CSV export, events,
# thumbnails and a full check (docs/vireo-log.md).
find_package(nlohmann_json 3 REQUIRED)
vireo_library(logread
  SOURCES chunk_prefetch.cpp log.cpp mapped_file.cpp summary.cpp columns.cpp csv_export.cpp events.cpp schema_check.cpp
          check.cpp report.cpp
  DEPS vireo::flightlog vireo::recorder vireo::base nlohmann_json::nlohmann_json Threads::Threads)

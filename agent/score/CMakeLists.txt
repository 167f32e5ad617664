# Scoring estimates against truth and onboard state (vireo-score).
vireo_library(score SOURCES score.cpp table.cpp tracking_score.cpp DEPS vireo::geometry vireo::sensor vireo::base vireo::text)
vireo_executable(vireo-score SOURCES main.cpp DEPS vireo::score vireo::io CLI11::CLI11)

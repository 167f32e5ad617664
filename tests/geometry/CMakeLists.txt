vireo_test(geometry_test SOURCES frames_test.cpp DEPS vireo::geometry LABELS unit)

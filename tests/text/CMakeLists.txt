# The shared text library: the strict number parser and the CSV reader.
vireo_test(vireo-test-text SOURCES number_test.cpp csv_test.cpp DEPS vireo::text LABELS unit)

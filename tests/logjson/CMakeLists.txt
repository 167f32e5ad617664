vireo_test(vireo-test-logjson SOURCES logjson_test.cpp DEPS vireo::logjson LABELS unit)
# The independent check: python3-jsonschema (./vireo setup installs it).
target_compile_definitions(vireo-test-logjson
  PRIVATE VIREO_LOGJSON_VALIDATOR="${CMAKE_CURRENT_SOURCE_DIR}/validate.py")

# Servoing (agent/control): the fuzzy controllers in the visual loop.
vireo_test(vireo-test-control SOURCES servoing_test.cpp DEPS vireo::control LABELS unit)
target_compile_definitions(vireo-test-control
  PRIVATE VIREO_CONTROLLERS_DIR="${PROJECT_SOURCE_DIR}/resources/controllers")

# Probation of a newly applied controller version (issue 16).
vireo_test(vireo-test-control-probation SOURCES probation_test.cpp DEPS vireo::control
           LABELS unit)

# The simulator: dynamics, sensors, scenarios, determinism (agent/sim).
vireo_test(vireo-test-sim
  SOURCES vehicle_test.cpp sensors_test.cpp scenario_test.cpp simulator_test.cpp
          camera_effects_test.cpp
  DEPS vireo::sim LABELS unit)
target_compile_definitions(vireo-test-sim
  PRIVATE VIREO_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/resources/scenarios")

# The agent built without the simulator (VIREO_WITH_SIM=OFF, preset nosim; CI's last pass): it
# holds none of the simulator's or the renderer's code, it refuses `--source sim` clearly, and it
# flies a recorded dataset (real aerial video, UAV123) through the tracker to the issue-12 floor.
set(VIREO_UAV123_DIR "${PROJECT_SOURCE_DIR}/../shared/data/uav123"
    CACHE PATH "Folder holding the UAV123 sequences (boat1, building4, person12_1, wakeboard10)")
add_test(NAME NoSim.UAV123building4ThroughTheAgent
         COMMAND sh ${PROJECT_SOURCE_DIR}/tests/tracking/uav123_agent_test.sh
                 $<TARGET_FILE:vireo-agent> $<TARGET_FILE:vireo-score> ${VIREO_UAV123_DIR}
                 building4 0.95)
set_tests_properties(NoSim.UAV123building4ThroughTheAgent PROPERTIES SKIP_RETURN_CODE 77
                     LABELS integration)
add_test(NAME NoSim.AgentRefusesTheSimulatorSourceClearly
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/nosim_test.sh refuses $<TARGET_FILE:vireo-agent>)
add_test(NAME NoSim.AgentHoldsNoSimulatorOrRendererCode
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/nosim_test.sh symbols $<TARGET_FILE:vireo-agent>)
set_tests_properties(NoSim.AgentRefusesTheSimulatorSourceClearly
                     NoSim.AgentHoldsNoSimulatorOrRendererCode PROPERTIES LABELS unit)

# docs/protocol.md quotes `vireo-link schema`; this fails when the two drift apart.
add_test(NAME ProtocolDoc.QuotesTheSchema
         COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:vireo-link>
                 -DDOC=${PROJECT_SOURCE_DIR}/docs/protocol.md
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_schema_doc.cmake)

# The probe's verdicts against a real agent.
add_test(NAME VireoLink.ProbeReportsHealthyAgent
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/probe_test.sh $<TARGET_FILE:vireo-agent>
                 $<TARGET_FILE:vireo-link>)

# ./vireo demo starts and stops the agent and the ground station together (issue 14).
add_test(NAME VireoDemo.StopsWhatItStartedAndFailsClearly
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/demo_test.sh
                 ${PROJECT_SOURCE_DIR}/shared/tools/run_demo.sh $<TARGET_FILE:vireo-agent>)
set_tests_properties(VireoDemo.StopsWhatItStartedAndFailsClearly PROPERTIES LABELS integration)

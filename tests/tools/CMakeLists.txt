# docs/protocol.md quotes `vireo-link schema`; this fails when the two drift apart.
add_test(NAME ProtocolDoc.QuotesTheSchema
         COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:vireo-link>
                 -DDOC=${PROJECT_SOURCE_DIR}/docs/protocol.md
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_schema_doc.cmake)

# The probe's verdicts against a real agent.
add_test(NAME VireoLink.ProbeReportsHealthyAgent
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/probe_test.sh $<TARGET_FILE:vireo-agent>
                 $<TARGET_FILE:vireo-link>)

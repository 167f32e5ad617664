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

# Issue 15's bar: no file over 500 lines and no function over 80 in agent/runtime and agent/io
# (the checker's own test first: it must catch a 501-line file and an 81-line function).
add_test(NAME CodeSize.CheckerCatchesLongFilesAndFunctions
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/check_code_size.sh --self-test)
add_test(NAME CodeSize.RuntimeAndIoFilesAndFunctionsAreShort
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/check_code_size.sh 500 80
                 ${PROJECT_SOURCE_DIR}/agent/runtime ${PROJECT_SOURCE_DIR}/agent/io)
set_tests_properties(CodeSize.CheckerCatchesLongFilesAndFunctions
                     CodeSize.RuntimeAndIoFilesAndFunctionsAreShort PROPERTIES LABELS unit)

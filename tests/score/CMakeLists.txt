# Scoring estimates against truth (vireo-score).
vireo_test(vireo-test-score SOURCES score_test.cpp tracking_score_test.cpp DEPS vireo::score LABELS unit)
# The tool itself: what escapes its main (issue 14).
vireo_test(vireo-test-score-tool SOURCES score_tool_test.cpp DEPS vireo::io LABELS integration)
target_compile_definitions(vireo-test-score-tool PRIVATE
  VIREO_SCORE_PATH="$<TARGET_FILE:vireo-score>")
add_dependencies(vireo-test-score-tool vireo-score)

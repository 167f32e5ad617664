# Helpers any test may link (one folder = one target): the independent MCAP reader check.
# Node (Debian's nodejs, or NodeSource's) runs tests/mcap_js/check.mjs; its npm packages are
# installed by ./vireo setup.
find_program(VIREO_NODE node DOC "Node.js, for the @mcap/core check of the flight logs")
add_library(vireo_test_support STATIC mcap_core.cpp)
target_include_directories(vireo_test_support PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/..")
target_link_libraries(vireo_test_support PUBLIC GTest::gtest PRIVATE vireo_options)
if(VIREO_NODE)
  set(node "${VIREO_NODE}")
else()
  set(node "")
endif()
target_compile_definitions(vireo_test_support PRIVATE
  VIREO_NODE="${node}"
  VIREO_MCAP_CHECK="${PROJECT_SOURCE_DIR}/tests/mcap_js/check.mjs")

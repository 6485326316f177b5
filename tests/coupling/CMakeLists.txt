add_executable(test_coupling test_impact.cc)
target_link_libraries(test_coupling PRIVATE softimpact_coupling GTest::gtest_main)
include(GoogleTest)
gtest_discover_tests(test_coupling PROPERTIES LABELS coupling)

add_executable(test_cli test_cli.cc)
target_link_libraries(test_cli PRIVATE GTest::gtest_main)
target_compile_definitions(test_cli PRIVATE SOFTIMPACT_BIN="$<TARGET_FILE:softimpact>")
add_dependencies(test_cli softimpact)
include(GoogleTest)
gtest_discover_tests(test_cli PROPERTIES LABELS apps)

# The statements' logic and the ensemble's statistics, on made-up measures.
add_executable(test_statements test_statements.cc)
target_link_libraries(test_statements softimpact_app GTest::gtest_main)
deal_ii_setup_target(test_statements)
gtest_discover_tests(test_statements PROPERTIES LABELS apps)

# The statements' logic and the ensemble's statistics on made-up measures; child processes
# from an argument vector, with hostile paths.
add_executable(test_studies test_statements.cc test_child_process.cc test_coupled_outputs.cc
                            test_converged_value.cc)
target_link_libraries(test_studies softimpact_studies GTest::gtest_main)
softimpact_link_plate(test_studies)
include(GoogleTest)
gtest_discover_tests(test_studies PROPERTIES LABELS studies)

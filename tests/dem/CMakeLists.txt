add_executable(test_dem test_contact.cc test_system.cc test_builder.cc test_thread_team.cc
                        test_files.cc)
target_link_libraries(test_dem PRIVATE softimpact_dem GTest::gtest_main)
include(GoogleTest)
gtest_discover_tests(test_dem PROPERTIES LABELS dem)

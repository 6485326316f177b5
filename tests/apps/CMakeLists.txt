add_executable(test_cli test_cli.cc)
target_link_libraries(test_cli PRIVATE GTest::gtest_main)
target_compile_definitions(test_cli PRIVATE SOFTIMPACT_BIN="$<TARGET_FILE:softimpact>")
add_dependencies(test_cli softimpact)
# Ensembles spread over ranks (mpirun -np 2 softimpact coupled --seeds): MPI comes with the plate.
if(TARGET softimpact_fem AND MPIEXEC_EXECUTABLE)
  target_compile_definitions(test_cli PRIVATE SOFTIMPACT_MPIEXEC="${MPIEXEC_EXECUTABLE}")
endif()
include(GoogleTest)
gtest_discover_tests(test_cli PROPERTIES LABELS apps)

# The statements' logic and the ensemble's statistics, on made-up measures.
add_executable(test_statements test_statements.cc)
target_link_libraries(test_statements softimpact_app GTest::gtest_main)
deal_ii_setup_target(test_statements)
gtest_discover_tests(test_statements PROPERTIES LABELS apps)

# Child processes from an argument vector, with hostile paths.
add_executable(test_child_process test_child_process.cc)
target_link_libraries(test_child_process softimpact_app GTest::gtest_main)
deal_ii_setup_target(test_child_process)
gtest_discover_tests(test_child_process PROPERTIES LABELS apps)

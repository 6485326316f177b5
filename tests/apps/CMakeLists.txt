add_executable(test_cli test_cli.cc)
target_link_libraries(test_cli PRIVATE GTest::gtest_main)
target_compile_definitions(test_cli PRIVATE SOFTIMPACT_BIN="$<TARGET_FILE:softimpact>")
add_dependencies(test_cli softimpact)
if(TARGET softimpact_fem)
  target_compile_definitions(test_cli PRIVATE SOFTIMPACT_HAVE_PLATE=1)
endif()
# Ensembles spread over ranks (mpirun -np 2 softimpact coupled --seeds): MPI comes with the plate.
if(TARGET softimpact_fem AND MPIEXEC_EXECUTABLE)
  target_compile_definitions(test_cli PRIVATE SOFTIMPACT_MPIEXEC="${MPIEXEC_EXECUTABLE}")
endif()
include(GoogleTest)
gtest_discover_tests(test_cli PROPERTIES LABELS apps)

# The scene-file fuzzer: hundreds of mutated scenes, each a result or a clean refusal.
add_executable(test_fuzz test_fuzz.cc)
target_link_libraries(test_fuzz PRIVATE GTest::gtest_main)
target_compile_definitions(test_fuzz PRIVATE SOFTIMPACT_BIN="$<TARGET_FILE:softimpact>")
add_dependencies(test_fuzz softimpact)
# Its cost puts it first on a fresh clone (no timings yet), beside the other long tests.
gtest_discover_tests(test_fuzz PROPERTIES LABELS apps TIMEOUT 1500 COST 400)

# The statements' logic and the ensemble's statistics, on made-up measures.
add_executable(test_statements test_statements.cc test_loading_phase.cc)
target_link_libraries(test_statements softimpact_app GTest::gtest_main)
softimpact_link_plate(test_statements)
gtest_discover_tests(test_statements PROPERTIES LABELS apps)

# Child processes from an argument vector, with hostile paths.
add_executable(test_child_process test_child_process.cc)
target_link_libraries(test_child_process softimpact_app GTest::gtest_main)
softimpact_link_plate(test_child_process)
gtest_discover_tests(test_child_process PROPERTIES LABELS apps)

# The scene grammar: patterns, the .prm syntax and its refusals.
add_executable(test_parameter_table test_parameter_table.cc)
target_link_libraries(test_parameter_table softimpact_app GTest::gtest_main)
softimpact_link_plate(test_parameter_table)
gtest_discover_tests(test_parameter_table PROPERTIES LABELS apps)

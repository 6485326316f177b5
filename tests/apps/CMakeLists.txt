add_executable(test_cli test_cli.cc)
target_link_libraries(test_cli PRIVATE GTest::gtest_main)
target_compile_definitions(test_cli PRIVATE SOFTIMPACT_BIN="$<TARGET_FILE:softimpact>"
                                           SOFTIMPACT_SCENES="${CMAKE_SOURCE_DIR}/scenes")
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

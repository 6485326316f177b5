# Plate tests (GoogleTest). One executable, several ctest entries; the MPI ones run on 2 ranks.
add_executable(fem_tests
  fem_test_main.cc
  test_fem_units.cc
  test_fem_static.cc
  test_fem_modes.cc
  test_fem_mapping.cc
  test_fem_dynamics.cc
  test_fem_command.cc
  test_fem_symmetric_block.cc
  test_failure_criteria.cc
  test_ply_damage.cc)
target_link_libraries(fem_tests softimpact_fem softimpact_dem GTest::gtest)
target_include_directories(fem_tests PRIVATE ${CMAKE_SOURCE_DIR})
deal_ii_setup_target(fem_tests)


# name filter ranks
function(softimpact_fem_test name filter ranks)
  if(ranks EQUAL 1)
    add_test(NAME ${name} COMMAND fem_tests --gtest_filter=${filter})
  else()
    add_test(NAME ${name}
             COMMAND ${MPIEXEC_EXECUTABLE} -np ${ranks} --oversubscribe $<TARGET_FILE:fem_tests>
                     --gtest_filter=${filter})
  endif()
  # Serial runs initialise MPI too (singleton), which also needs the root permission.
  set_tests_properties(${name} PROPERTIES LABELS fem ENVIRONMENT "${SOFTIMPACT_MPI_ENV}" PROCESSORS ${ranks}
                                          TIMEOUT 600)
endfunction()

softimpact_fem_test(fem_units "Laminate.*:Material.*:Parameters.*:Messages.*:Criteria.*" 1)
softimpact_fem_test(fem_static "StaticPlate.*:PlateMesh.*:PlyDamage.*" 1)
softimpact_fem_test(fem_modes "Modes.*:Modes/*" 1)
softimpact_fem_test(fem_mapping_np1 "Mapping.*" 1)
softimpact_fem_test(fem_mapping_np2 "Mapping.*" 2)
softimpact_fem_test(fem_dynamics "Dynamics.*:-Dynamics.SameTransientOnOneAndTwoRanks" 1)
softimpact_fem_test(fem_transient_np2 "Dynamics.SameTransientOnOneAndTwoRanks" 2)
softimpact_fem_test(fem_command_np1 "Command.*" 1)
softimpact_fem_test(fem_command_np2 "Command.*" 2)
softimpact_fem_test(fem_symmetric_block_np1 "SymmetricBlock.*" 1)
softimpact_fem_test(fem_symmetric_block_np2 "SymmetricBlock.*" 2)
softimpact_fem_test(fem_ply_damage_np2 "PlyDamage.First*" 2)

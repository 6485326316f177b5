add_executable(test_coupling test_impact.cc test_run_state.cc test_interface_mesh.cc test_elastic_target.cc
               test_modal_plate.cc test_model_ladder.cc test_loading_phase.cc
               test_exchange_stability.cc)
target_link_libraries(test_coupling PRIVATE softimpact_coupling GTest::gtest_main)
include(GoogleTest)
gtest_discover_tests(test_coupling PROPERTIES LABELS coupling)

# The scene grammar: patterns, the .prm syntax and its refusals.
add_executable(test_scene test_parameter_table.cc)
target_link_libraries(test_scene softimpact_scene GTest::gtest_main)
softimpact_link_plate(test_scene)
gtest_discover_tests(test_scene PROPERTIES LABELS coupling)

# The plate behind the exchange: needs MPI (the plate tests' main), 1 and 2 ranks.
if(TARGET softimpact_fem)
  add_executable(test_coupling_plate test_plate_coupling.cc test_plate_ladder.cc ${CMAKE_SOURCE_DIR}/tests/fem/fem_test_main.cc)
  target_link_libraries(test_coupling_plate softimpact_coupling_plate GTest::gtest)
  target_include_directories(test_coupling_plate PRIVATE ${CMAKE_SOURCE_DIR})
  deal_ii_setup_target(test_coupling_plate)
  add_test(NAME coupling_plate_exchange_np1
           COMMAND test_coupling_plate --gtest_filter=PlateExchange.*)
  add_test(NAME coupling_plate_exchange_np2
           COMMAND ${MPIEXEC_EXECUTABLE} -np 2 --oversubscribe $<TARGET_FILE:test_coupling_plate>
                   --gtest_filter=PlateExchange.*)
  add_test(NAME coupling_plate_impedance
           COMMAND test_coupling_plate --gtest_filter=PlateImpact.*)
  add_test(NAME coupling_plate_modal COMMAND test_coupling_plate --gtest_filter=PlateModal.*:PlateModalStress.*)
  add_test(NAME coupling_plate_modal_stress_np2
           COMMAND ${MPIEXEC_EXECUTABLE} -np 2 --oversubscribe $<TARGET_FILE:test_coupling_plate>
                   --gtest_filter=PlateModalStress.*)
  add_test(NAME coupling_plate_ranks_np1
           COMMAND test_coupling_plate --gtest_filter=PlateRanks.*)
  add_test(NAME coupling_plate_ranks_np2
           COMMAND ${MPIEXEC_EXECUTABLE} -np 2 --oversubscribe $<TARGET_FILE:test_coupling_plate>
                   --gtest_filter=PlateRanks.*)
  set(_ranks_env "${SOFTIMPACT_MPI_ENV};SOFTIMPACT_RANKS_FILE=${CMAKE_CURRENT_BINARY_DIR}/small_bag_force_np1.txt")
  set_tests_properties(coupling_plate_ranks_np1 PROPERTIES LABELS "coupling;fem"
                       ENVIRONMENT "${_ranks_env}" FIXTURES_SETUP one_rank_history TIMEOUT 600)
  set_tests_properties(coupling_plate_ranks_np2 PROPERTIES LABELS "coupling;fem"
                       ENVIRONMENT "${_ranks_env}" FIXTURES_REQUIRED one_rank_history
                       PROCESSORS 2 TIMEOUT 600)
  add_test(NAME coupling_plate_ladder COMMAND test_coupling_plate --gtest_filter=PlateLadder.*)
  set_tests_properties(coupling_plate_exchange_np1 coupling_plate_impedance coupling_plate_modal
                       coupling_plate_ladder PROPERTIES
                       LABELS "coupling;fem" ENVIRONMENT "${SOFTIMPACT_MPI_ENV}" TIMEOUT 600)
  set_tests_properties(coupling_plate_exchange_np2 coupling_plate_modal_stress_np2 PROPERTIES
                       LABELS "coupling;fem" ENVIRONMENT "${SOFTIMPACT_MPI_ENV}" PROCESSORS 2 TIMEOUT 600)
endif()

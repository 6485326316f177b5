# The deal.II plate. Only this directory (and tests/fem) includes deal.II.
add_library(softimpact_fem
  laminate.cc
  failure_criteria.cc
  ply_damage.cc
  plate_parameters.cc
  mesh_steps.cc
  library_messages.cc
  material_tensors.cc
  plate_solver_setup.cc
  plate_solver_points.cc
  plate_solver_recovery.cc
  plate_solver_modal_stress.cc
  plate_solver_dynamics.cc
  plate_output.cc
  plate_model.cc
  ranks.cc
  plate_solver_interface.cc
  symmetric_block_matrix.cc
  plate_command.cc)
target_include_directories(softimpact_fem PUBLIC $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}>
                                                 $<INSTALL_INTERFACE:include/softimpact>)
target_compile_options(softimpact_fem PRIVATE ${SOFTIMPACT_WARNINGS})
# No contraction into fused multiply-adds in the stiffness product: its AVX2 kernel and its
# scalar twin (chosen at run time) then give the same bits, whatever -march.
set_source_files_properties(symmetric_block_matrix.cc PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
deal_ii_setup_target(softimpact_fem)


# The sparse K u product against deal.II's MatrixFree (docs/coupling.md): a benchmark, off by
# default (the matrix-free headers cost about a minute of compile).
option(SOFTIMPACT_MATRIX_FREE_BENCH "Build plate_products, sparse against matrix-free K u" OFF)
if(SOFTIMPACT_MATRIX_FREE_BENCH)
  add_executable(plate_products plate_products.cc)
  target_link_libraries(plate_products softimpact_fem)
  deal_ii_setup_target(plate_products)
endif()

# The studies: what the commands share and what users script. The paper study and its ensemble,
# the coupled experiment and its ensemble, the throughput bench, the paper's statements, jobs
# side by side, child processes and the charts drawn by the plotting scripts (studies/plots/).
add_library(softimpact_studies STATIC paper_tests.cc paper_study.cc paper_ensemble.cc statements.cc
            rung_results.cc coupled_outputs.cc coupled_ensemble.cc coupled_experiment.cc
            throughput_bench.cc lammps_peer.cc side_by_side.cc child_process.cc plots.cc
            threshold.cc converged_value.cc mesh_convergence.cc)
target_link_libraries(softimpact_studies PUBLIC softimpact_scene)
target_compile_options(softimpact_studies PRIVATE ${SOFTIMPACT_WARNINGS})
if(SOFTIMPACT_PYTHON)
  target_compile_definitions(softimpact_studies PRIVATE SOFTIMPACT_PYTHON="${SOFTIMPACT_PYTHON}")
endif()

# Plot scripts next to the binary: build/share/softimpact.
file(GLOB _plots ${CMAKE_CURRENT_SOURCE_DIR}/plots/*.py)
foreach(_p ${_plots})
  get_filename_component(_n ${_p} NAME)
  configure_file(${_p} ${CMAKE_BINARY_DIR}/share/softimpact/${_n} COPYONLY)
endforeach()

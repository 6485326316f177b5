# The command-line programs: plain C++ (parameter_table.cc reads the .prm/.json scene files); the
# plate comes in through softimpact_coupling_plate when the build has it.
add_library(softimpact_app STATIC parameter_table.cc parameters.cc scene_file.cc checkpoint.cc study.cc resources.cc result_folder.cc stop_request.cc child_process.cc options.cc run_command.cc snapshots.cc coupled.cc paper.cc statements.cc sweep.cc bench.cc lammps_peer.cc pulse.cc loading_phase.cc)
target_link_libraries(softimpact_app softimpact_coupling softimpact_coupling_plate Boost::headers) # JSON scenes
target_compile_options(softimpact_app PRIVATE ${SOFTIMPACT_WARNINGS})
# boost 1.74's property_tree still includes the old bind header, which announces itself.
target_compile_definitions(softimpact_app PRIVATE BOOST_BIND_GLOBAL_PLACEHOLDERS)
if(SOFTIMPACT_PYTHON)
  target_compile_definitions(softimpact_app PRIVATE SOFTIMPACT_PYTHON="${SOFTIMPACT_PYTHON}")
endif()

add_executable(softimpact softimpact.cc)
target_link_libraries(softimpact softimpact_app)
target_compile_options(softimpact PRIVATE ${SOFTIMPACT_WARNINGS})
if(TARGET softimpact_fem)
  target_link_libraries(softimpact softimpact_fem)
  target_compile_definitions(softimpact PRIVATE SOFTIMPACT_HAVE_FEM)
endif()
softimpact_link_plate(softimpact)

# The default coupled scene, which `softimpact coupled` runs, next to the binary too.
configure_file(${CMAKE_SOURCE_DIR}/scenes/coupled_plate.prm
               ${CMAKE_BINARY_DIR}/share/softimpact/coupled_plate.prm COPYONLY)
# Plot scripts next to the binary: build/share/softimpact.
file(GLOB _plots ${CMAKE_CURRENT_SOURCE_DIR}/plots/*.py)
foreach(_p ${_plots})
  get_filename_component(_n ${_p} NAME)
  configure_file(${_p} ${CMAKE_BINARY_DIR}/share/softimpact/${_n} COPYONLY)
endforeach()

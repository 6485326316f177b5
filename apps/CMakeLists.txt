# The command-line programs: options, messages and calls into the libraries (studies/, coupling/).
add_library(softimpact_app STATIC options.cc run_command.cc coupled.cc threshold.cc convergence.cc paper.cc
            sweep.cc bench.cc)
target_link_libraries(softimpact_app softimpact_studies)
target_compile_options(softimpact_app PRIVATE ${SOFTIMPACT_WARNINGS})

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

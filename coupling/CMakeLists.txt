# The coupling layer: the target interface, the rigid plane, the impact run, the load map, and
# the force windows' analysis (pulse, loading phase, spread over bags). Plain C++ like dem/; the
# deal.II plate adapter joins when fem/ offers it.
add_library(softimpact_coupling STATIC rigid_plane.cc load_map.cc impact_run.cc run_state.cc physical_scales.cc
            interface_mesh.cc spring_mass.cc modal_plate.cc exchange_stability.cc elastic_target.cc model_ladder.cc
            pulse.cc loading_phase.cc spread.cc stop_request.cc progress_line.cc result_folder.cc
            run_files.cc checkpoints.cc relative_error.cc)
target_link_libraries(softimpact_coupling PUBLIC softimpact_dem)
target_compile_options(softimpact_coupling PRIVATE ${SOFTIMPACT_WARNINGS})

# The target factory and the deal.II plate as a deformable target: only this library links fem/
# (through its deal.II-free plate_model.h), so the rest of coupling/ builds without deal.II; a
# build without the plate gets the factory with plate rungs that refuse. MPI comes with the
# plate: job_ranks.cc spreads ensembles over its ranks (SOFTIMPACT_HAVE_MPI).
if(TARGET softimpact_fem)
  add_library(softimpact_coupling_plate STATIC target_choice.cc plate_rungs.cc plate_body.cc
              plate_damage.cc modal_damage.cc
              reduction_cache.cc job_ranks.cc)
  target_link_libraries(softimpact_coupling_plate PUBLIC softimpact_coupling softimpact_fem)
  target_compile_definitions(softimpact_coupling_plate PRIVATE SOFTIMPACT_HAVE_MPI)
  target_compile_options(softimpact_coupling_plate PRIVATE ${SOFTIMPACT_WARNINGS})
else()
  # Without deal.II the same factory, whose plate rungs refuse to run.
  add_library(softimpact_coupling_plate STATIC target_choice.cc no_plate_rungs.cc job_ranks.cc)
  target_link_libraries(softimpact_coupling_plate PUBLIC softimpact_coupling)
  target_compile_options(softimpact_coupling_plate PRIVATE ${SOFTIMPACT_WARNINGS})
endif()

# Scenes and their runs, what a program drives an impact with: the scene's entries and files
# (.prm or JSON), the bags from the cached cube, one impact run of a scene with its output files
# and ParaView series, and the resources a scene's runs need.
add_library(softimpact_scene STATIC scene.cc parameter_table.cc scene_file.cc snapshots.cc
            resources.cc bags.cc scene_run.cc)
target_link_libraries(softimpact_scene PUBLIC softimpact_coupling_plate PRIVATE Boost::headers)
target_compile_options(softimpact_scene PRIVATE ${SOFTIMPACT_WARNINGS})
# boost 1.74's property_tree still includes the old bind header, which announces itself.
target_compile_definitions(softimpact_scene PRIVATE BOOST_BIND_GLOBAL_PLACEHOLDERS)

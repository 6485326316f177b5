# The coupling layer: the target interface, the rigid plane, the impact run and the load map.
# Plain C++ like dem/; the deal.II plate adapter joins when fem/ offers it.
add_library(softimpact_coupling STATIC rigid_plane.cc load_map.cc impact_run.cc)
target_link_libraries(softimpact_coupling PUBLIC softimpact_dem)
target_compile_options(softimpact_coupling PRIVATE ${SOFTIMPACT_WARNINGS})

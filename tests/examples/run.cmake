# examples/ built against a fresh install (tests/installed_project.cmake), then each program run
# (docs/architecture.md): a coupled impact on the modal plate
# from a scene file, and a target of the user's own against the spring-mass rung. Called by
# ctest with BUILD, SOURCE, WORK and CXX.
include(${CMAKE_CURRENT_LIST_DIR}/../installed_project.cmake)
step("own_oscillator" ${WORK}/build/own_oscillator)
# A small bag (R = 4 mm from a cube of 9^3 grains) on a coarse isotropic plate: the example
# costs seconds, not the default scene's minute of compaction.
file(WRITE ${WORK}/plate.prm "subsection Material\n  set Type = isotropic\nend\n"
           "subsection Mesh\n  set Cells x = 6\n  set Cells y = 4\nend\n")
file(WRITE ${WORK}/scene.prm "subsection Impactor\n  set Radius = 4\nend\n"
           "subsection Compaction\n  set Grains per side = 9\n"
           "  set Cache directory = ${WORK}/cache\nend\n"
           "subsection Units\n  set Length = 0.001\n  set Mass = 1.0471975511966e-05\n"
           "  set Stiffness = 10471975.511966\nend\n"
           "subsection Target\n  set Plate file = ${WORK}/plate.prm\nend\n")
step("modal_plate_impact" ${WORK}/build/modal_plate_impact ${WORK}/scene.prm)

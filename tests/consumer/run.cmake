# The consumer project (its own floor as a target) built against a fresh install, then run.
# Called by ctest with BUILD, SOURCE, WORK and CXX.
include(${CMAKE_CURRENT_LIST_DIR}/../installed_project.cmake)
step("running" ${WORK}/build/consumer)

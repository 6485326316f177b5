# Programs of a user's own that drive SoftImpact through its installed libraries alone
# (docs/architecture.md): configure with -DCMAKE_PREFIX_PATH=<where SoftImpact is installed>.
# The test suite builds and runs them against a fresh install (examples_against_installed_tree).
cmake_minimum_required(VERSION 3.16)
project(SoftImpactExamples LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(SoftImpact 0.1 REQUIRED)

# A bag from a scene file, on the plate's modal rung: the peak force in newtons.
add_executable(modal_plate_impact modal_plate_impact.cc)
target_link_libraries(modal_plate_impact SoftImpact::scene)

# A target of the user's own: a one-degree-of-freedom oscillator behind the public elastic-body
# interface, against the built-in spring-mass rung.
add_executable(own_oscillator own_oscillator.cc)
target_link_libraries(own_oscillator SoftImpact::coupling)

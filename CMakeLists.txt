cmake_minimum_required(VERSION 3.16)

# Release unless the user asks otherwise: the DEM hot loops are useless at -O0.
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SOFTIMPACT_WITH_FEM "Build the deal.II plate (fem/)" ON)
# Developer switch: build only fem/ and tests/fem (the plate can be worked on while the rest is
# being edited).
option(SOFTIMPACT_FEM_ONLY "Build only fem/ and its tests" OFF)

# deal.II must be found before project() so that it can seed the compiler cache variables. A
# build without the plate needs no deal.II at all.
if(SOFTIMPACT_WITH_FEM OR SOFTIMPACT_FEM_ONLY)
  find_package(deal.II 9.4 REQUIRED HINTS ${DEAL_II_DIR} /usr/lib/x86_64-linux-gnu/cmake/deal.II)
  set(_softimpact_build_type ${CMAKE_BUILD_TYPE})
  deal_ii_initialize_cached_variables()
  set(CMAKE_BUILD_TYPE ${_softimpact_build_type} CACHE STRING "Build type" FORCE)
endif()
# deal.II's cache seeding empties the Release flags (its targets get theirs from
# deal_ii_setup_target); our own libraries need them, with or without deal.II. -fno-math-errno
# lets sqrt be one instruction; it changes no result.
if(NOT CMAKE_CXX_FLAGS_RELEASE)
  set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG -fno-math-errno" CACHE STRING "Release flags" FORCE)
endif()

project(SoftImpact VERSION 0.1.0 LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_package(OpenMP)
find_package(GTest REQUIRED)
find_package(Boost 1.66 REQUIRED) # header-only: property_tree reads JSON scenes
find_package(Python3 COMPONENTS Interpreter)
# Plots need Debian's matplotlib: prefer the system interpreter, which sees it.
set(SOFTIMPACT_PYTHON "" CACHE FILEPATH "Python interpreter that imports matplotlib")
if(NOT SOFTIMPACT_PYTHON)
  foreach(cand /usr/bin/python3 ${Python3_EXECUTABLE})
    if(EXISTS ${cand})
      execute_process(COMMAND ${cand} -c "import matplotlib, numpy" RESULT_VARIABLE _rc
                      OUTPUT_QUIET ERROR_QUIET)
      if(_rc EQUAL 0)
        set(SOFTIMPACT_PYTHON ${cand} CACHE FILEPATH "Python interpreter that imports matplotlib" FORCE)
        break()
      endif()
    endif()
  endforeach()
endif()
if(SOFTIMPACT_PYTHON)
  message(STATUS "Plots with ${SOFTIMPACT_PYTHON}")
else()
  message(WARNING "No python3 with matplotlib found: figures will not be drawn")
endif()

# AddressSanitizer and UndefinedBehaviorSanitizer on every target of ours (docs/reliability.md):
# for hunting memory and undefined-behaviour errors, several times slower; never for timing.
option(SOFTIMPACT_SANITIZE "Build with -fsanitize=address,undefined" OFF)
if(SOFTIMPACT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()

# Strict warnings on our own code only (libraries, programs and tests); CI makes them errors.
option(SOFTIMPACT_WERROR "Treat warnings in our own code as errors" OFF)
set(SOFTIMPACT_WARNINGS -Wall -Wextra -Wpedantic)
if(SOFTIMPACT_WERROR)
  list(APPEND SOFTIMPACT_WARNINGS -Werror)
endif()

# A program that links the plate links deal.II as deal.II asks (its flags and libraries); without
# the plate there is nothing to add.
function(softimpact_link_plate target)
  if(TARGET softimpact_fem)
    deal_ii_setup_target(${target})
  endif()
endfunction()

enable_testing()
# MPI tests (fem/, and the plate behind the coupling) run as root in CI: OpenMPI needs these in
# their ENVIRONMENT, set per test and never globally.
set(SOFTIMPACT_MPI_ENV "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1")
if(NOT MPIEXEC_EXECUTABLE)
  find_program(MPIEXEC_EXECUTABLE NAMES mpiexec mpirun)
endif()

if(SOFTIMPACT_FEM_ONLY)
  add_subdirectory(dem)
  add_subdirectory(fem)
  add_subdirectory(tests/fem)
  add_executable(softimpact_plate_dev apps/plate_dev.cc)
  target_link_libraries(softimpact_plate_dev softimpact_fem softimpact_dem)
  deal_ii_setup_target(softimpact_plate_dev)
  return()
endif()
add_subdirectory(dem)
if(SOFTIMPACT_WITH_FEM)
  add_subdirectory(fem)
endif()
add_subdirectory(coupling)
add_subdirectory(studies)
add_subdirectory(apps)
add_subdirectory(tests)
include(cmake/install.cmake)

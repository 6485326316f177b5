add_compile_options(${SOFTIMPACT_WARNINGS}) # the tests are our code too
add_subdirectory(dem)
add_subdirectory(coupling)
add_subdirectory(studies)
add_subdirectory(apps)
if(TARGET softimpact_fem)
  add_subdirectory(fem)
endif()

# The installed component in another project (cmake/install.cmake, tests/consumer).
add_test(NAME consumer_against_installed_tree
         COMMAND ${CMAKE_COMMAND} -DBUILD=${CMAKE_BINARY_DIR}
                 -DSOURCE=${CMAKE_SOURCE_DIR}/tests/consumer -DWORK=${CMAKE_BINARY_DIR}/consumer
                 -DCXX=${CMAKE_CXX_COMPILER} -P ${CMAKE_SOURCE_DIR}/tests/consumer/run.cmake)
set_tests_properties(consumer_against_installed_tree PROPERTIES LABELS install TIMEOUT 600)
# The examples (examples/: a coupled impact on the modal plate, a target of the user's own),
# built against a fresh install of their own. The modal plate needs the deal.II build.
if(TARGET softimpact_fem)
  add_test(NAME examples_against_installed_tree
           COMMAND ${CMAKE_COMMAND} -DBUILD=${CMAKE_BINARY_DIR}
                   -DSOURCE=${CMAKE_SOURCE_DIR}/examples -DWORK=${CMAKE_BINARY_DIR}/examples
                   -DCXX=${CMAKE_CXX_COMPILER} -P ${CMAKE_SOURCE_DIR}/tests/examples/run.cmake)
  set_tests_properties(examples_against_installed_tree PROPERTIES LABELS install TIMEOUT 900
                       ENVIRONMENT "${SOFTIMPACT_MPI_ENV}")
endif()

# The house's rules on the source tree (docs/architecture.md): the layers' includes, the size of
# apps/ and of its command files, no function over 100 lines.
set(_house_python ${Python3_EXECUTABLE})
if(NOT _house_python)
  set(_house_python ${SOFTIMPACT_PYTHON})
endif()
if(_house_python)
  add_test(NAME house_rules COMMAND ${_house_python} ${CMAKE_SOURCE_DIR}/tests/house/house_rules.py
                                    ${CMAKE_SOURCE_DIR})
  set_tests_properties(house_rules PROPERTIES LABELS house)
endif()

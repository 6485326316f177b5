add_compile_options(${SOFTIMPACT_WARNINGS}) # the tests are our code too
add_subdirectory(dem)
add_subdirectory(coupling)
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

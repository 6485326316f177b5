# A project of its own against the installed SoftImpact: installs the build tree BUILD into a
# fresh prefix under WORK, then configures and builds the project SOURCE against that prefix
# alone (with the compiler CXX). Included by the scripts that then run its programs
# (tests/consumer/run.cmake, tests/examples/run.cmake); `step` runs one command or fails.
file(REMOVE_RECURSE ${WORK})
function(step what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${SOURCE}: ${what} failed (${rc})")
  endif()
endfunction()
step("cmake --install" ${CMAKE_COMMAND} --install ${BUILD} --prefix ${WORK}/prefix)
step("configuring against the installed tree" ${CMAKE_COMMAND} -S ${SOURCE} -B ${WORK}/build
     -DCMAKE_PREFIX_PATH=${WORK}/prefix -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER=${CXX})
step("building" ${CMAKE_COMMAND} --build ${WORK}/build)

# Installs the build tree into a fresh prefix, then configures, builds and runs the consumer
# project against that prefix alone. Called by ctest with BUILD, SOURCE, WORK and CXX.
file(REMOVE_RECURSE ${WORK})
function(step what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "consumer: ${what} failed (${rc})")
  endif()
endfunction()
step("cmake --install" ${CMAKE_COMMAND} --install ${BUILD} --prefix ${WORK}/prefix)
step("configuring against the installed tree" ${CMAKE_COMMAND} -S ${SOURCE} -B ${WORK}/build
     -DCMAKE_PREFIX_PATH=${WORK}/prefix -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER=${CXX})
step("building" ${CMAKE_COMMAND} --build ${WORK}/build)
step("running" ${WORK}/build/consumer)

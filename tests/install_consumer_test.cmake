# Installs the build tree into a fresh prefix, then configures, builds and runs the
# consumer project (tests/consumer) against that prefix alone; then runs the installed
# vkservo from another directory with a shipped model by name.
#   cmake -DBUILD=<build dir> -DSOURCE=<tests/consumer> -DWORK=<scratch dir> -DMODEL=name.onnx -DREFERENCE=a.png -DCURRENT=b.png -P this
foreach(var BUILD SOURCE WORK MODEL REFERENCE CURRENT)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "install_consumer_test.cmake needs -D${var}")
  endif()
endforeach()
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}/elsewhere")
function(step)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE result OUTPUT_VARIABLE out ERROR_VARIABLE err
                  WORKING_DIRECTORY "${WORK}/elsewhere")
  if(NOT result EQUAL 0)
    message(FATAL_ERROR "failed (${result}): ${ARGN}\n${out}\n${err}")
  endif()
  set(step_output "${out}" PARENT_SCOPE)
endfunction()
step(${CMAKE_COMMAND} --install "${BUILD}" --prefix "${WORK}/prefix")
step(${CMAKE_COMMAND} -S "${SOURCE}" -B "${WORK}/build" -DCMAKE_PREFIX_PATH=${WORK}/prefix -DCMAKE_BUILD_TYPE=Release)
step(${CMAKE_COMMAND} --build "${WORK}/build" -j 2)
step("${WORK}/build/consumer" "${WORK}/prefix/share/vkservo/models/${MODEL}" "${REFERENCE}" "${CURRENT}")
message(STATUS "${step_output}")
# The installed tool finds its shipped model by name, from a directory that has none.
if(EXISTS "${WORK}/prefix/bin/vkservo")
  step("${WORK}/prefix/bin/vkservo" info --model "${MODEL}")
  string(REGEX MATCH "^[^\n]*" first_line "${step_output}")
  message(STATUS "installed vkservo: ${first_line}")
endif()

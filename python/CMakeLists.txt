# The `vkservo` Python module (pybind11): the estimator for numpy images. Built when
# Debian's pybind11-dev and the Python headers are there; the tests run with the Python
# that has numpy (Debian's /usr/bin/python3, not a bare pyenv first on PATH).
if(EXISTS /usr/bin/python3 AND NOT Python3_EXECUTABLE)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG QUIET)
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(STATUS "vkservo Python module: not built (needs pybind11-dev and python3-dev)")
  return()
endif()
pybind11_add_module(vkservo_python vkservo_module.cpp)
set_target_properties(vkservo_python PROPERTIES OUTPUT_NAME vkservo)
target_link_libraries(vkservo_python PRIVATE vkservo_estimator)
set(VKSERVO_PYTHON_EXECUTABLE ${Python3_EXECUTABLE} CACHE INTERNAL "the Python the module is built for (its tests run with it)")
install(TARGETS vkservo_python LIBRARY DESTINATION lib/python3/dist-packages)

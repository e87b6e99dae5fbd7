# The bottom layer: error types, pose maths and label conventions. Eigen only: no Vulkan,
# no OpenCV, so every other library (runtime, network, servo) may stand on it.
find_package(Eigen3 REQUIRED NO_MODULE)
add_library(vkservo_core src/pose.cpp src/files.cpp src/image_file.cpp src/page_release.cpp)
add_library(vkservo::core ALIAS vkservo_core)
set_target_properties(vkservo_core PROPERTIES EXPORT_NAME core)
target_include_directories(vkservo_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(vkservo_core PUBLIC Eigen3::Eigen)
install(TARGETS vkservo_core EXPORT vkservoTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

add_library(vkservo_runtime
  src/vk_check.cpp
  src/device_info.cpp
  src/context.cpp
  src/pipeline_cache.cpp
  src/pipeline.cpp
  src/buffer.cpp
  src/transfer.cpp
  src/descriptor_arena.cpp
  src/sequence.cpp)
add_library(vkservo::runtime ALIAS vkservo_runtime)
set_target_properties(vkservo_runtime PROPERTIES EXPORT_NAME runtime)
target_include_directories(vkservo_runtime PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(vkservo_runtime PUBLIC Vulkan::Vulkan vkservo_shaders)
install(TARGETS vkservo_runtime EXPORT vkservoTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

# The error types alone (header-only, no Vulkan): for servo/, which knows no Vulkan.
add_library(vkservo_errors INTERFACE)
target_include_directories(vkservo_errors INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_target_properties(vkservo_errors PROPERTIES EXPORT_NAME errors)
install(TARGETS vkservo_errors EXPORT vkservoTargets)

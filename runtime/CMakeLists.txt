add_library(vkservo_runtime
  src/vk_check.cpp
  src/device_info.cpp
  src/device_limits.cpp
  src/context.cpp
  src/pipeline_cache.cpp
  src/shader_interface.cpp
  src/push_constants.cpp
  src/pipeline.cpp
  src/buffer.cpp
  src/transfer.cpp
  src/descriptor_arena.cpp
  src/sequence.cpp)
add_library(vkservo::runtime ALIAS vkservo_runtime)
set_target_properties(vkservo_runtime PROPERTIES EXPORT_NAME runtime)
target_include_directories(vkservo_runtime PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(vkservo_runtime PUBLIC vkservo_core Vulkan::Vulkan)
install(TARGETS vkservo_runtime EXPORT vkservoTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

add_library(vkservo_network
  src/layer.cpp
  src/layer_checks.cpp
  src/kernel_policy.cpp
  src/kernel_variants.cpp
  src/device_support.cpp
  src/kernel_tuner.cpp
  src/weight_arena.cpp
  src/half_float.cpp
  src/conv2d_layer.cpp
  src/conv2d_winograd.cpp
  src/roofline.cpp
  src/maxpool2d_layer.cpp
  src/lrn_layer.cpp
  src/lrn_maxpool_layer.cpp
  src/dense_layer.cpp
  src/dense_chain_layer.cpp
  src/layer_chain.cpp
  src/op_case.cpp
  src/window_size.cpp
  src/network_desc.cpp
  src/preprocess_spec.cpp
  src/layer_factory.cpp
  src/activation_plan.cpp
  src/siamese_program.cpp
  src/onnx_graph.cpp
  src/onnx_import.cpp
  src/preprocess.cpp
  src/pose_output.cpp)
add_library(vkservo::network ALIAS vkservo_network)
set_target_properties(vkservo_network PROPERTIES EXPORT_NAME network)
target_include_directories(vkservo_network PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
find_package(Protobuf REQUIRED)  # ONNXConfig.cmake needs protobuf::libprotobuf first
find_package(ONNX REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc)
find_package(Eigen3 REQUIRED NO_MODULE)
target_link_libraries(vkservo_network PUBLIC vkservo_core vkservo_runtime vkservo_shaders opencv_core Eigen3::Eigen
                                      PRIVATE onnx onnx_proto opencv_imgproc)

# The CPU reference of every op (plain loops, double accumulation): the oracle for the
# tests, the benchmarks' output check and `vkservo smoke`. It shares only the parameter
# structs with the Vulkan layers, never their shape logic.
add_library(vkservo_reference reference/cpu_ops.cpp reference/op_check.cpp reference/cpu_network.cpp)
add_library(vkservo::reference ALIAS vkservo_reference)
set_target_properties(vkservo_reference PROPERTIES EXPORT_NAME reference)
target_include_directories(vkservo_reference PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/reference> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/vkservo/reference>)
target_link_libraries(vkservo_reference PUBLIC vkservo_network)

install(TARGETS vkservo_network vkservo_reference EXPORT vkservoTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES reference/cpu_ops.hpp reference/op_check.hpp reference/cpu_network.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/vkservo/reference)

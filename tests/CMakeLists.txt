find_package(GTest REQUIRED)
include(GoogleTest)

add_library(vkservo_test_support STATIC vulkan_fixture.cpp)
target_link_libraries(vkservo_test_support PUBLIC vkservo_network vkservo_reference GTest::gtest)

# One program per part of the house; CTest runs each test case as its own process.
function(vkservo_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE vkservo_test_support GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endfunction()

vkservo_test(runtime_tests runtime_device_test.cpp runtime_pipeline_test.cpp runtime_sequence_test.cpp)
vkservo_test(op_tests conv2d_test.cpp maxpool2d_test.cpp lrn_test.cpp dense_test.cpp layer_chain_test.cpp)
vkservo_test(network_tests activation_plan_test.cpp siamese_program_test.cpp)
vkservo_test(onnx_tests onnx_import_test.cpp)
find_package(Protobuf REQUIRED)
find_package(ONNX REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS dnn)
target_link_libraries(onnx_tests PRIVATE onnx_proto opencv_dnn)
target_compile_definitions(onnx_tests PRIVATE VKSERVO_FIXTURE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/fixtures")

find_package(CLI11 REQUIRED)
add_executable(vkservo_cli main.cpp devices_command.cpp kernels_command.cpp smoke_command.cpp model_commands.cpp
  sim_options.cpp sim_commands.cpp servo_command.cpp servo_report.cpp eval_command.cpp
  kernel_options.cpp tune_command.cpp track_command.cpp judge_command.cpp)
set_target_properties(vkservo_cli PROPERTIES OUTPUT_NAME vkservo)
find_package(OpenCV REQUIRED COMPONENTS imgcodecs imgproc)
target_link_libraries(vkservo_cli PRIVATE vkservo_eval vkservo_reference CLI11::CLI11 opencv_imgcodecs opencv_imgproc)
install(TARGETS vkservo_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

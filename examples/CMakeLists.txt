# Examples a user starts from; built with the project (VKSERVO_BUILD_EXAMPLES), run by a test.
add_executable(servo_your_robot servo_your_robot.cpp)
target_link_libraries(servo_your_robot PRIVATE vkservo::vkservo)

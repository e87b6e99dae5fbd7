# A project that uses an installed vkservo as a user's would: find_package, link, run.
# tests/install_consumer_test.cmake installs the build into a fresh prefix, then
# configures, builds and runs this against it.
cmake_minimum_required(VERSION 3.25)
project(vkservo_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(vkservo REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE vkservo::network)

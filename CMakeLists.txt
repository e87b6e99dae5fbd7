cmake_minimum_required(VERSION 3.25)
project(vkservo VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  # The CPU reference and lavapipe both want optimised code; tests run in minutes, not hours.
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(VKSERVO_BUILD_TESTS "Build the GoogleTest suite" ON)
option(VKSERVO_BUILD_BENCH "Build the Google Benchmark suite" ON)
option(VKSERVO_BUILD_APPS "Build the vkservo command-line tool" ON)

include(GNUInstallDirs)
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)

find_package(Vulkan REQUIRED)
find_program(GLSLANG_VALIDATOR glslangValidator REQUIRED)

# Vulkan structs are initialised as {sType} by design: the rest is zero.
add_compile_options(-Wall -Wextra -Wpedantic -Wno-missing-field-initializers)

add_subdirectory(core)
add_subdirectory(shaders)
add_subdirectory(runtime)
add_subdirectory(network)
add_subdirectory(servo)

if(VKSERVO_BUILD_APPS)
  add_subdirectory(apps)
endif()
if(VKSERVO_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(VKSERVO_BUILD_BENCH)
  add_subdirectory(bench)
endif()

# find_package(vkservo) after cmake --install
include(CMakePackageConfigHelpers)
install(EXPORT vkservoTargets NAMESPACE vkservo:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/vkservo)
configure_package_config_file(cmake/vkservoConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/vkservoConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/vkservo)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/vkservoConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/vkservoConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/vkservoConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/vkservo)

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
option(VKSERVO_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(VKSERVO_FUZZ "Build the libFuzzer targets (clang; implies VKSERVO_SANITIZE)" OFF)

include(GNUInstallDirs)
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)

find_package(Vulkan REQUIRED)
find_program(GLSLANG_VALIDATOR glslangValidator REQUIRED)

# Vulkan structs are initialised as {sType} by design: the rest is zero.
add_compile_options(-Wall -Wextra -Wpedantic -Wno-missing-field-initializers)
if(VKSERVO_SANITIZE OR VKSERVO_FUZZ)
  # Any undefined behaviour ends the process (a test or fuzz run then fails), as a memory error does.
  set(sanitizers -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_compile_options(${sanitizers})
  add_link_options(${sanitizers})
endif()
if(VKSERVO_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "VKSERVO_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)  # coverage for the fuzzer, in every library
endif()

add_subdirectory(core)
add_subdirectory(shaders)
add_subdirectory(runtime)
add_subdirectory(network)
add_subdirectory(servo)
add_subdirectory(estimator)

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

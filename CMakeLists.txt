cmake_minimum_required(VERSION 3.25)
project(lensvp VERSION 0.1.0 LANGUAGES C CXX)

# Debian's libsystemc is built for C++17: everything links against it with exactly -std=c++17.
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(LENSVP_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(LENSVP_BENCHMARKS "Build the Google Benchmark targets" ON)

add_compile_options(-Wall -Wextra)
if(LENSVP_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(PkgConfig REQUIRED)
pkg_check_modules(SYSTEMC REQUIRED IMPORTED_TARGET systemc>=2.3.4 tlm)
find_package(OpenCV 4.6 REQUIRED COMPONENTS core imgproc imgcodecs videoio calib3d)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(GTest REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
if(LENSVP_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

enable_testing()
include(GoogleTest)

add_subdirectory(sw)
add_subdirectory(models)
add_subdirectory(platform)
add_subdirectory(tests)

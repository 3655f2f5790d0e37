cmake_minimum_required(VERSION 3.20)
project(semroad VERSION 0.1 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(SEMROAD_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SEMROAD_BUILD_TESTS "Build the tests" ON)
option(SEMROAD_BUILD_BENCHMARKS "Build the benchmarks" ON)
option(SEMROAD_WITH_TORCH "Build the learned detector (libtorch)" ON)
option(SEMROAD_FUZZ "Build the readers' libFuzzer binaries (clang; tools/fuzz.sh)" OFF)

add_compile_options(-Wall -Wextra)
if(SEMROAD_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()
if(SEMROAD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "SEMROAD_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  # Every file is instrumented for coverage; fuzz/CMakeLists.txt links libFuzzer's main.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Ceres 2.1 REQUIRED)
find_package(ZLIB REQUIRED)
find_package(Threads REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs features2d video calib3d)
list(APPEND CMAKE_MODULE_PATH /usr/share/cmake/geographiclib)
find_package(GeographicLib REQUIRED)
find_library(TINYGLTF_LIBRARY tinygltf REQUIRED)
find_package(embree 3 REQUIRED)
find_package(opengv REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
if(SEMROAD_WITH_TORCH)
  find_package(Torch REQUIRED)
endif()
find_path(STB_INCLUDE_DIR stb_image.h PATH_SUFFIXES stb REQUIRED)

# Debian's tinygltf is a shared library whose header includes <stb_image.h> from /usr/include/stb.
add_library(tinygltf_imported INTERFACE)
target_link_libraries(tinygltf_imported INTERFACE ${TINYGLTF_LIBRARY})
target_include_directories(tinygltf_imported SYSTEM INTERFACE ${STB_INCLUDE_DIR})

# Precompiled headers: the standard, Eigen and OpenCV headers that most files include (and
# GoogleTest in tests). Parsing them took a third to a half of a typical file's compile time.
option(SEMROAD_PRECOMPILE_HEADERS "Precompile the common headers of each target" ON)
# semroad_precompile_headers(target [extra headers...]) or (target REUSE_FROM other_target).
function(semroad_precompile_headers target)
  if(NOT SEMROAD_PRECOMPILE_HEADERS)
    return()
  endif()
  if(ARGV1 STREQUAL "REUSE_FROM")
    target_precompile_headers(${target} REUSE_FROM ${ARGV2})
  else()
    target_precompile_headers(${target} PRIVATE
      <algorithm> <array> <cmath> <cstdint> <functional> <map> <memory> <optional> <sstream>
      <string> <vector> <Eigen/Core> <Eigen/Geometry> <opencv2/core.hpp> <opencv2/imgproc.hpp>
      ${ARGN})
  endif()
endfunction()

if(SEMROAD_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()
if(SEMROAD_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

# Library folders, bottom to top (DESIGN.md): core never depends on sensors or sim.
add_subdirectory(core)
add_subdirectory(sensors)
add_subdirectory(sim)
add_subdirectory(tools)
add_subdirectory(fuzz)
if(SEMROAD_BUILD_TESTS)
  add_subdirectory(tests)
endif()

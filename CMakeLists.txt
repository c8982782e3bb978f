cmake_minimum_required(VERSION 3.25)
project(finray VERSION 0.1.0 DESCRIPTION "Swimming fish by control-axis FFD, path traced" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# -Wextra's missing-field-initializers also fires on C++20 designated
# initializers in GCC 12, where leaving members at their defaults is the point.
add_compile_options(-Wall -Wextra -Wno-missing-field-initializers)
# CI builds with warnings as errors (the build is warning-free with GCC 12).
option(FINRAY_WERROR "Treat compiler warnings as errors" OFF)
if(FINRAY_WERROR)
  add_compile_options(-Werror)
endif()

option(FINRAY_BUILD_TESTS "Build the tests" ON)
option(FINRAY_BUILD_BENCH "Build the benchmarks" ON)

# Every dependency is a Debian 12 package (scripts/install-deps installs them).
find_package(embree 3 REQUIRED)            # libembree-dev
# OpenImageIO and OpenEXR through pkg-config: Debian 12's CMake config of
# OpenImageIO names /usr/include/opencv4, which exists only with libopencv-dev,
# and Imath's names a Python module that is not installed.
find_package(PkgConfig REQUIRED)           # pkg-config
pkg_check_modules(OpenImageIO REQUIRED IMPORTED_TARGET OpenImageIO)  # libopenimageio-dev
pkg_check_modules(OpenEXR REQUIRED IMPORTED_TARGET OpenEXR)          # libopenexr-dev (EXR through OpenImageIO)
find_package(TBB REQUIRED)                 # libtbb-dev (oneTBB)
find_package(TinyGLTF REQUIRED)            # libtinygltf-dev
find_package(assimp 5 REQUIRED)            # libassimp-dev (model formats beyond glTF)
find_package(nlohmann_json 3.10 REQUIRED)  # nlohmann-json3-dev
find_package(CLI11 REQUIRED)               # libcli11-dev
# OpenCV's core and imgproc alone (libopencv-imgproc-dev), for the photo fish's
# image work (fish/photo.h). Debian ships OpenCV's CMake config and pkg-config
# file only in libopencv-dev, which brings every other module (and Qt, VTK):
# the two libraries are found directly.
find_path(OpenCV_INCLUDE_DIR opencv2/imgproc.hpp PATH_SUFFIXES opencv4 REQUIRED)
find_library(OpenCV_CORE_LIBRARY opencv_core REQUIRED)
find_library(OpenCV_IMGPROC_LIBRARY opencv_imgproc REQUIRED)
add_library(opencv_imgproc_only INTERFACE)
target_include_directories(opencv_imgproc_only SYSTEM INTERFACE ${OpenCV_INCLUDE_DIR})
target_link_libraries(opencv_imgproc_only INTERFACE ${OpenCV_IMGPROC_LIBRARY} ${OpenCV_CORE_LIBRARY})

# Layers, bottom up: core (value types) <- deform, renderer, fish <- swim <- app <- finray.
add_subdirectory(core)
add_subdirectory(deform)
add_subdirectory(renderer)
add_subdirectory(fish)
add_subdirectory(swim)
add_subdirectory(app)

if(FINRAY_BUILD_TESTS)
  find_package(GTest REQUIRED)             # libgtest-dev
  enable_testing()
  add_subdirectory(tests)
endif()
if(FINRAY_BUILD_BENCH)
  find_package(benchmark REQUIRED)         # libbenchmark-dev
  add_subdirectory(bench)
endif()

cmake_minimum_required(VERSION 3.16)
project(acslam VERSION 0.1.0 LANGUAGES CXX)
include(GNUInstallDirs)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(ACSLAM_BUILD_APPS "Build apps/acslam-cli" ON)
option(ACSLAM_BUILD_TESTS "Build the Catch2 unit tests" ON)
option(ACSLAM_BUILD_BENCH "Build the benchmark" ON)
option(ACSLAM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(ACSLAM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(mrpt-slam 2.5 REQUIRED)   # pulls bayes, obs, maps, poses, random, config
find_package(mrpt-tclap 2.5 REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)  # Figures.cpp only

add_subdirectory(libacslam)
if(ACSLAM_BUILD_APPS)
  add_subdirectory(apps/acslam-cli)
endif()
if(ACSLAM_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(ACSLAM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

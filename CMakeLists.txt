cmake_minimum_required(VERSION 3.16)
project(acslam VERSION 0.1.0 LANGUAGES CXX)
include(GNUInstallDirs)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(ACSLAM_FUZZ "Build the libFuzzer targets of tests/fuzz (Clang; ASan + UBSan)" OFF)
# A fuzzing build is the library and its fuzzers only, unless asked for more.
if(ACSLAM_FUZZ)
  set(_acslam_default_targets OFF)
else()
  set(_acslam_default_targets ON)
endif()
option(ACSLAM_BUILD_APPS "Build apps/acslam-cli" ${_acslam_default_targets})
option(ACSLAM_BUILD_TESTS "Build the Catch2 unit tests" ${_acslam_default_targets})
option(ACSLAM_BUILD_BENCH "Build the benchmark" ${_acslam_default_targets})
option(ACSLAM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(ACSLAM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(ACSLAM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "ACSLAM_FUZZ=ON needs Clang (libFuzzer), not ${CMAKE_CXX_COMPILER_ID}: "
                        "apt-get install clang libclang-rt-14-dev, then configure a fresh build "
                        "directory with CXX=clang++ (or run scripts/fuzz.sh)")
  endif()
  # Coverage instrumentation for libFuzzer in everything compiled here (libacslam too); each
  # fuzzer links libFuzzer's main (tests/fuzz/CMakeLists.txt). -O1 comes last, so it wins over
  # the build type's level; scripts/fuzz.sh builds type Debug, so assert() and Eigen's checks
  # stay on, and _GLIBCXX_ASSERTIONS checks container indices that ASan cannot see.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer -g -O1 -D_GLIBCXX_ASSERTIONS)
  add_link_options(-fsanitize=address,undefined)
endif()

# By the layer that needs them (libacslam/CMakeLists.txt; cmake/acslamConfig.cmake.in).
find_package(mrpt-obs 2.5 REQUIRED)     # filter: pulls bayes, poses, math, random, config
find_package(Eigen3 3.3 REQUIRED NO_MODULE)  # filter
find_package(Ceres 2.1 REQUIRED)        # smoother: Ceres Solver (Debian's libceres-dev)
find_package(mrpt-opengl 2.5 REQUIRED)  # evaluation: RunMap.h, the .3Dscene of a run
find_package(mrpt-slam 2.5 REQUIRED)    # evaluation: MRPT's baselines (pulls maps)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)  # evaluation/Figures*.cpp only
find_package(mrpt-gui 2.5 REQUIRED)     # app: LiveView.cpp, the window of run --live
find_package(X11 REQUIRED)              # app: LiveView.cpp, is there a display (XOpenDisplay)
# app: LiveView_gui_thread.cpp, MRPT's WxSubsystem.h (headers only: libwxgtk3.2-dev)
find_package(wxWidgets REQUIRED COMPONENTS base core)
find_package(mrpt-tclap 2.5 REQUIRED)   # app: SlamApp.cpp, the CLI's parser

set(ACSLAM_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/acslam)
add_subdirectory(libacslam)

# find_package(acslam [COMPONENTS ...]) for others: acslamConfig.cmake (finds each wanted
# layer's dependencies, then its exported targets: libacslam/CMakeLists.txt) and its version
# file (0.x: same minor).
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/acslamConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/acslamConfig.cmake INSTALL_DESTINATION ${ACSLAM_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/acslamConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/acslamConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/acslamConfigVersion.cmake
        DESTINATION ${ACSLAM_CMAKE_DIR})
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
if(ACSLAM_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

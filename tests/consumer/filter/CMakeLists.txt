# A project that uses only acslam's filter layer: find_package(acslam COMPONENTS filter) finds
# MRPT's obs and Eigen, not Ceres, mrpt-slam, mrpt-gui, X11 or OpenCV; it links acslam::filter alone.
# Built and run by tests/install_consumer.sh (CTest install_and_consume), which also checks the
# program's ELF dependencies.
cmake_minimum_required(VERSION 3.16)
project(acslam_filter_consumer LANGUAGES CXX)
find_package(acslam 0.1 REQUIRED COMPONENTS filter)
foreach(t acslam::smoother acslam::data acslam::evaluation acslam::app acslam::acslam)
  if(TARGET ${t})
    message(FATAL_ERROR "find_package(acslam COMPONENTS filter) defined ${t}")
  endif()
endforeach()
add_executable(filter_only_kf_slam_demo filter_only_kf_slam_demo.cpp)
target_link_libraries(filter_only_kf_slam_demo PRIVATE acslam::filter)

# A project that uses an installed acslam: find_package(acslam), link acslam::acslam.
# Built and run by tests/install_consumer.sh (CTest install_and_consume).
cmake_minimum_required(VERSION 3.16)
project(acslam_consumer LANGUAGES CXX)
find_package(acslam 0.1 REQUIRED)
add_executable(replay_kf_slam_demo replay_kf_slam_demo.cpp)
target_link_libraries(replay_kf_slam_demo PRIVATE acslam::acslam)

add_executable(acslam-cli main.cpp)
target_link_libraries(acslam-cli PRIVATE acslam::acslam)
target_compile_options(acslam-cli PRIVATE -Wall -Wextra -Wpedantic)
install(TARGETS acslam-cli)

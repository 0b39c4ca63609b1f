# The benchmark (not a CTest: it measures timings). Run: acslam_bench --help
add_executable(acslam_bench acslam_bench.cpp)
# Runs, datasets and the filter: evaluation is the highest layer it includes.
target_link_libraries(acslam_bench PRIVATE acslam::evaluation)
target_compile_options(acslam_bench PRIVATE -Wall -Wextra)
target_compile_definitions(acslam_bench PRIVATE ACSLAM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

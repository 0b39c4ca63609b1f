# Catch2 v2 (Debian 12: 2.13.10) ships Catch2WithMain, so no test TU compiles Catch's main.
find_package(Catch2 REQUIRED)
include(Catch)
add_executable(acslam_tests
  test_range_bearing.cpp
  test_landmark_ekf.cpp
  test_resampling.cpp
  test_rawlog.cpp
  test_options.cpp
  test_simulator.cpp
  test_figures.cpp
  test_ground_truth.cpp
  test_metrics.cpp
  test_compare.cpp
  test_equivalence.cpp
  test_slam.cpp
  test_fastslam_pdf.cpp
  test_importers.cpp
  test_calibration.cpp
  test_cli.cpp
  test_run_map.cpp
  test_progress.cpp
  test_resume.cpp
  test_loop_closure.cpp
  test_consistency.cpp
  test_smoother.cpp
)
target_link_libraries(acslam_tests PRIVATE acslam::acslam Catch2::Catch2WithMain)
# As for libacslam's RunMap.cpp: UBSan misreads the layout of mrpt::opengl's classes.
if(ACSLAM_SANITIZE)
  set_source_files_properties(test_run_map.cpp PROPERTIES COMPILE_OPTIONS -fno-sanitize=alignment)
endif()
# test_figures.cpp reads the PNGs back with cv::imread.
target_link_libraries(acslam_tests PRIVATE ${OpenCV_LIBS})
target_include_directories(acslam_tests SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
# The tests of private parts (the step's stages, the loop closer, data/detail/mrclam_files.h)
# include their headers from src/.
target_include_directories(acslam_tests PRIVATE ${PROJECT_SOURCE_DIR}/libacslam/src)
# test_smoother.cpp checks the smoother's Ceres cost functions (src/smoother/detail/Factors.h).
target_link_libraries(acslam_tests PRIVATE Ceres::ceres)
target_compile_options(acslam_tests PRIVATE -Wall -Wextra)
target_compile_definitions(acslam_tests PRIVATE
  ACSLAM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  ACSLAM_MRPT_DATASETS="/usr/share/mrpt/datasets"
  ACSLAM_SHARED_DATASETS="${PROJECT_SOURCE_DIR}/../shared/datasets")
# A test whose data is absent ends its process with ACSLAM_SKIP_CODE (test_common.h,
# dataPresent()), which CTest reports as skipped, not passed.
catch_discover_tests(acslam_tests EXTRA_ARGS --warn NoTests
                     PROPERTIES SKIP_RETURN_CODE 77 ENVIRONMENT ACSLAM_SKIP_CODE=77)
# MRPT's own apps (package mrpt-apps) read what acslam-cli simulate writes.
if(TARGET acslam-cli)
  add_test(NAME mrpt_apps_accept_simulated_rawlog
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/mrpt_apps_accept_rawlog.sh
                   $<TARGET_FILE:acslam-cli> ${PROJECT_SOURCE_DIR})
  # SIGINT / SIGTERM keep a run's outputs; an interrupted compare resumes to the same tables.
  add_test(NAME interrupt_and_resume
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/interrupt_resume.sh $<TARGET_FILE:acslam-cli>)
  # run --live: one-line error without a display; under Xvfb the window shows the scene
  # (screenshot checked by image_colours) and closing it stops the run (packages xvfb,
  # x11-apps, netpbm). Skipped (77) where Xvfb cannot start.
  add_executable(acslam_image_colours image_colours.cpp)
  target_link_libraries(acslam_image_colours PRIVATE ${OpenCV_LIBS})
  target_include_directories(acslam_image_colours SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
  add_test(NAME live_view
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/live_view.sh $<TARGET_FILE:acslam-cli>
                   $<TARGET_FILE:acslam_image_colours> ${PROJECT_SOURCE_DIR})
  set_tests_properties(live_view PROPERTIES SKIP_RETURN_CODE 77)
  # compare as shards under GNU parallel (Debian package parallel), merged = the whole run.
  add_test(NAME compare_shards_under_gnu_parallel
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/parallel_shards.sh $<TARGET_FILE:acslam-cli>)
endif()
# The installed package, found and linked by a project outside the tree (tests/consumer).
add_test(NAME install_and_consume
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install_consumer.sh ${CMAKE_COMMAND}
                 ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${CMAKE_CXX_COMPILER}
                 $<IF:$<BOOL:${ACSLAM_SANITIZE}>,ON,OFF>)
# The documentation: every table in README.md and docs/*.md with the command (and commit) that
# made it or marked as a reference table, README.md at most 200 lines, relative links resolve.
add_test(NAME docs_tables
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/docs_tables.sh ${PROJECT_SOURCE_DIR})
# The house by layer: every file of libacslam in its layer's folder, includes only within its
# layer or downward (detail < filter < data < evaluation < app), none over 900 lines.
add_test(NAME layering
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/layering.sh ${PROJECT_SOURCE_DIR})

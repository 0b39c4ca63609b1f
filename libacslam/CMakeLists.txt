# Sources by layer, lowest first: a layer includes only itself and the layers listed before
# it, and src/detail/ (docs/usage.md#layout; the CTest `layering` checks it: tests/layering.sh).
add_library(acslam
  # filter/: the particle filter and its parts
  src/filter/range_bearing.cpp
  src/filter/LandmarkEKF.cpp
  src/filter/SharedLandmarkMap.cpp
  src/filter/SharedPath.cpp
  src/filter/Resampling.cpp
  src/filter/MotionModel.cpp
  src/filter/JointCompatibility.cpp
  src/filter/LoopClosure.cpp
  src/filter/FastSlamPdf.cpp
  src/filter/FastSlamPdf_association.cpp
  src/filter/FastSlamPdf_TOptions.cpp
  src/filter/FastSlamPdf_map.cpp
  src/filter/FastSlamPdf_closure.cpp
  # data/: rawlogs, datasets, ground truth, importers, the simulator, calibration
  src/data/RawlogReader.cpp
  src/data/Dataset.cpp
  src/data/GroundTruth.cpp
  src/data/Importers.cpp
  src/data/Simulator.cpp
  src/data/Calibration.cpp
  src/data/Calibration_victoria_park.cpp
  src/data/Calibration_mrclam.cpp
  # evaluation/: runs, metrics, MRPT's baselines, comparisons, figures
  src/evaluation/Metrics.cpp
  src/evaluation/MrptBaselines.cpp
  src/evaluation/SlamRun.cpp
  src/evaluation/SlamRun_config.cpp
  src/evaluation/SlamRun_outputs.cpp
  src/evaluation/Compare.cpp
  src/evaluation/Compare_report.cpp
  src/evaluation/Compare_tables.cpp
  src/evaluation/Soak.cpp
  src/evaluation/Figures.cpp
  src/evaluation/Figures_map.cpp
  src/evaluation/Figures_plot.cpp
  src/evaluation/RunMap.cpp
  src/evaluation/Interrupt.cpp
  # app/: the CLI as a class, its progress line and live view
  src/app/SlamApp.cpp
  src/app/ProgressLine.cpp
  src/app/LiveView.cpp
)
add_library(acslam::acslam ALIAS acslam)
# UBSan's alignment check misfires on mrpt::opengl objects: a non-virtual base (e.g.
# CRenderizableShaderTriangles) sits at an offset that is not a multiple of the 32 bytes its
# virtual base CRenderizable needs, which is legal, but GCC checks the base's full alignment.
if(ACSLAM_SANITIZE OR ACSLAM_FUZZ)
  set_source_files_properties(src/evaluation/RunMap.cpp src/app/LiveView.cpp
                              PROPERTIES COMPILE_OPTIONS -fno-sanitize=alignment)
endif()
target_compile_features(acslam PUBLIC cxx_std_17)
target_compile_options(acslam PRIVATE -Wall -Wextra -Wpedantic)
target_include_directories(acslam PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# Private headers, by the layer they serve: "detail/ini.h" (every layer), "data/detail/...".
target_include_directories(acslam PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(acslam PUBLIC mrpt::slam mrpt::opengl mrpt::tclap Eigen3::Eigen)
# The live view's window (LiveView.cpp) stays out of the public headers too.
target_link_libraries(acslam PRIVATE mrpt::gui X11::X11)
# OpenCV draws the figures (evaluation/Figures*.cpp) and stays out of the public headers.
target_link_libraries(acslam PRIVATE ${OpenCV_LIBS})
target_include_directories(acslam SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
install(TARGETS acslam EXPORT acslamTargets)
install(DIRECTORY include/acslam DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT acslamTargets NAMESPACE acslam:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/acslam)

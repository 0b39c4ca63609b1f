add_library(acslam
  src/range_bearing.cpp
  src/LandmarkEKF.cpp
  src/SharedLandmarkMap.cpp
  src/MotionModel.cpp
  src/Resampling.cpp
  src/FastSlamPdf.cpp
  src/FastSlamPdf_TOptions.cpp
  src/FastSlamPdf_map.cpp
  src/FastSlamPdf_closure.cpp
  src/SharedPath.cpp
  src/JointCompatibility.cpp
  src/LoopClosure.cpp
  src/RawlogReader.cpp
  src/GroundTruth.cpp
  src/Metrics.cpp
  src/Dataset.cpp
  src/Importers.cpp
  src/Calibration.cpp
  src/Simulator.cpp
  src/MrptBaselines.cpp
  src/SlamRun.cpp
  src/Compare.cpp
  src/Soak.cpp
  src/Figures.cpp
  src/RunMap.cpp
  src/LiveView.cpp
  src/ProgressLine.cpp
  src/Interrupt.cpp
  src/SlamApp.cpp
)
add_library(acslam::acslam ALIAS acslam)
# UBSan's alignment check misfires on mrpt::opengl objects: a non-virtual base (e.g.
# CRenderizableShaderTriangles) sits at an offset that is not a multiple of the 32 bytes its
# virtual base CRenderizable needs, which is legal, but GCC checks the base's full alignment.
if(ACSLAM_SANITIZE OR ACSLAM_FUZZ)
  set_source_files_properties(src/RunMap.cpp src/LiveView.cpp
                              PROPERTIES COMPILE_OPTIONS -fno-sanitize=alignment)
endif()
target_compile_features(acslam PUBLIC cxx_std_17)
target_compile_options(acslam PRIVATE -Wall -Wextra -Wpedantic)
target_include_directories(acslam PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(acslam PUBLIC mrpt::slam mrpt::opengl mrpt::tclap Eigen3::Eigen)
# The live view's window (LiveView.cpp) stays out of the public headers too.
target_link_libraries(acslam PRIVATE mrpt::gui X11::X11)
# OpenCV draws the figures (Figures.cpp) and stays out of the public headers.
target_link_libraries(acslam PRIVATE ${OpenCV_LIBS})
target_include_directories(acslam SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
install(TARGETS acslam EXPORT acslamTargets)
install(DIRECTORY include/acslam DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT acslamTargets NAMESPACE acslam:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/acslam)

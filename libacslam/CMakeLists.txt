# One static library per layer, lowest first: a layer includes only itself and the layers listed
# before it, and src/detail/ (docs/usage.md#layout; the CTest `layering` checks the folders), and
# it links only layers below it, so the linker holds the layers too. Each layer is installed
# as its own component of find_package(acslam COMPONENTS ...) (cmake/acslamConfig.cmake.in),
# with only its own dependencies; acslam::acslam is all five. data does not use the smoother
# and links filter alone; evaluation links both.

# acslam_layer(LAYER SOURCES...): the static library acslam_LAYER, acslam::LAYER in-tree and
# when installed (export set acslam-LAYER-targets), public headers include/acslam/LAYER/ and
# its umbrella include/acslam/LAYER.h.
function(acslam_layer layer)
  set(t acslam_${layer})
  add_library(${t} ${ARGN})
  add_library(acslam::${layer} ALIAS ${t})
  set_target_properties(${t} PROPERTIES EXPORT_NAME ${layer})
  target_compile_features(${t} PUBLIC cxx_std_17)
  target_compile_options(${t} PRIVATE -Wall -Wextra -Wpedantic)
  target_include_directories(${t} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  # Private headers, by the layer they serve: "detail/ini.h" (every layer), "data/detail/...".
  target_include_directories(${t} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  install(TARGETS ${t} EXPORT acslam-${layer}-targets)
  install(EXPORT acslam-${layer}-targets NAMESPACE acslam:: DESTINATION ${ACSLAM_CMAKE_DIR})
endfunction()

# filter/: the particle filter and its parts. Its headers use MRPT's bayes, obs, poses, math,
# random, config and typemeta: mrpt::obs brings them all (it links poses, which links bayes,
# which links math and config). Not mrpt-slam, not OpenCV, not a window.
acslam_layer(filter
  src/filter/range_bearing.cpp
  src/filter/LandmarkEKF.cpp
  src/filter/SharedLandmarkMap.cpp
  src/filter/SharedPath.cpp
  src/filter/Resampling.cpp
  src/filter/Flattening.cpp
  src/filter/Genealogy.cpp
  src/filter/Drift.cpp
  src/filter/MotionModel.cpp
  src/filter/JointCompatibility.cpp
  src/filter/LoopClosure.cpp
  src/filter/FastSlamOptions.cpp
  src/filter/FastSlamPdf.cpp
  src/filter/Measurements.cpp
  src/filter/step/Measurements.cpp
  src/filter/step/ParticleStep.cpp
  src/filter/step/Prior.cpp
  src/filter/step/Closure.cpp
  src/filter/step/Association.cpp
  src/filter/step/Map.cpp
  src/filter/step/Bookkeeping.cpp
)
target_link_libraries(acslam_filter PUBLIC mrpt::obs Eigen3::Eigen)

# smoother/: nonlinear least squares over poses and landmarks (odometry and range-bearing
# factors, Ceres Solver). Built on filter's measurement model (range_bearing.h) alone; Ceres
# stays out of its public headers, but a static library's link line needs it.
acslam_layer(smoother
  src/smoother/Factors.cpp
  src/smoother/Smoother.cpp
)
target_link_libraries(acslam_smoother PUBLIC acslam::filter)
target_link_libraries(acslam_smoother PRIVATE Ceres::ceres)

# data/: rawlogs, datasets, ground truth, importers, the simulator, calibration. MRPT's obs,
# io, serialization and system, which filter's mrpt::obs already brings.
acslam_layer(data
  src/data/RawlogReader.cpp
  src/data/Dataset.cpp
  src/data/GroundTruth.cpp
  src/data/Importers.cpp
  src/data/Simulator.cpp
  src/data/Calibration.cpp
  src/data/Calibration_victoria_park.cpp
  src/data/Calibration_mrclam.cpp
)
target_link_libraries(acslam_data PUBLIC acslam::filter)

# evaluation/: runs, metrics, MRPT's baselines, comparisons, figures, the smoother's floor.
acslam_layer(evaluation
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
  src/evaluation/Floor.cpp
)
# RunMap.h hands out an mrpt::opengl::COpenGLScene (map.3Dscene).
# Floor.h hands out the smoother's options and results.
target_link_libraries(acslam_evaluation PUBLIC acslam::data acslam::smoother mrpt::opengl)
# MRPT's baselines (MrptBaselines.cpp: CRangeBearingKFSLAM2D, CMetricMapBuilderRBPF) and the
# laser's grid (mrpt::maps, which mrpt::slam links) stay out of the public headers.
target_link_libraries(acslam_evaluation PRIVATE mrpt::slam)
# OpenCV draws the figures (evaluation/Figures*.cpp) and stays out of the public headers.
target_link_libraries(acslam_evaluation PRIVATE ${OpenCV_LIBS})
target_include_directories(acslam_evaluation SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})

# app/: the CLI as a class, its progress line and live view. Its public headers need only
# evaluation's: the CLI's parser (SlamApp.cpp) and the live view's window (LiveView.cpp) stay
# out of them.
acslam_layer(app
  src/app/SlamApp.cpp
  src/app/SlamApp_cli.cpp
  src/app/SlamApp_data.cpp
  src/app/ProgressLine.cpp
  src/app/LiveView.cpp
  src/app/LiveView_gui_thread.cpp
)
target_link_libraries(acslam_app PUBLIC acslam::evaluation)
target_link_libraries(acslam_app PRIVATE mrpt::tclap mrpt::gui X11::X11)
# MRPT's WxSubsystem.h, which LiveView_gui_thread.cpp needs to end MRPT's GUI thread, includes
# wxWidgets' headers: their flags there only. The inline virtual functions those headers emit
# name wxWidgets' base library, so it is linked too (mrpt::gui loads it anyway).
set_property(SOURCE src/app/LiveView_gui_thread.cpp APPEND PROPERTY INCLUDE_DIRECTORIES
             ${wxWidgets_INCLUDE_DIRS})
set_property(SOURCE src/app/LiveView_gui_thread.cpp APPEND PROPERTY COMPILE_DEFINITIONS
             ${wxWidgets_DEFINITIONS})
target_link_libraries(acslam_app PRIVATE ${wxWidgets_LIBRARIES})

# UBSan's alignment check misfires on mrpt::opengl objects: a non-virtual base (e.g.
# CRenderizableShaderTriangles) sits at an offset that is not a multiple of the 32 bytes its
# virtual base CRenderizable needs, which is legal, but GCC checks the base's full alignment.
if(ACSLAM_SANITIZE OR ACSLAM_FUZZ)
  set_source_files_properties(src/evaluation/RunMap.cpp src/app/LiveView.cpp
                              PROPERTIES COMPILE_OPTIONS -fno-sanitize=alignment)
endif()

# acslam::acslam: everything (the CLI, the tests).
add_library(acslam INTERFACE)
add_library(acslam::acslam ALIAS acslam)
target_link_libraries(acslam INTERFACE acslam::filter acslam::smoother acslam::data
                                       acslam::evaluation acslam::app)
install(TARGETS acslam EXPORT acslam-targets)
install(EXPORT acslam-targets NAMESPACE acslam:: DESTINATION ${ACSLAM_CMAKE_DIR})

install(DIRECTORY include/acslam DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

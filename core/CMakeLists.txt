add_library(semroad_core
  common/file_io.cc
  common/semantic_class.cc
  estimation/batch_solve.cc
  estimation/gnss_inertial.cc
  estimation/gnss_track.cc
  estimation/imu_preintegration.cc
  eval/map_eval.cc
  eval/perception_eval.cc
  eval/tracking_eval.cc
  geometry/catmull_rom.cc
  geometry/curve_projection.cc
  geometry/geodesy.cc
  geometry/ground_plane.cc
  geometry/hungarian.cc
  geometry/marking_shapes.cc
  geometry/pinhole_camera.cc
  geometry/random.cc
  geometry/se3.cc
  io/csv.cc
  io/dataset.cc
  io/frame_labels.cc
  io/messages.cc
  io/tum.cc
  map/map_view.cc
  map/semantic_map.cc
  plot/top_view_canvas.cc
  mapping/lane_landmarks.cc
  mapping/mapping_pipeline.cc
  mapping/reidentification.cc
  mapping/semantic_landmarks.cc
  mapping/spline_initialization.cc
  perception/ground_view.cc
  perception/ground_sign_detector.cc
  perception/image_detector.cc
  perception/pole_detector.cc
  tracking/frame_motion.cc
  tracking/frame_tracker.cc
  tracking/ground_reprojection.cc
  perception/lane_detector.cc
  perception/point_features.cc
)
target_include_directories(semroad_core PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(semroad_core SYSTEM PRIVATE ${GeographicLib_INCLUDE_DIRS})
target_link_libraries(semroad_core PUBLIC Eigen3::Eigen Ceres::ceres opencv_core opencv_imgproc opencv_imgcodecs opencv_features2d opencv_video PRIVATE ${GeographicLib_LIBRARIES} yaml-cpp nlohmann_json::nlohmann_json ZLIB::ZLIB)

if(SEMROAD_BUILD_TESTS)
  add_executable(semroad_core_test
    geometry/catmull_rom_test.cc
    estimation/factors/factors_test.cc
    estimation/factors/spline_observation_factor_test.cc
    estimation/imu_preintegration_test.cc
    eval/perception_eval_test.cc
    geometry/curve_projection_test.cc
    geometry/geodesy_test.cc
    geometry/ground_plane_test.cc
    geometry/hungarian_test.cc
    tracking/frame_tracker_test.cc
    tracking/ground_reprojection_test.cc
    geometry/pinhole_camera_test.cc
    geometry/random_test.cc
    map/semantic_map_test.cc
    geometry/se3_test.cc
  )
  target_link_libraries(semroad_core_test PRIVATE semroad_core semroad_test_support GTest::gmock GTest::gtest_main ZLIB::ZLIB)
  gtest_discover_tests(semroad_core_test DISCOVERY_TIMEOUT 60)
endif()

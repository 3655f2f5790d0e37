add_library(semroad_core
  common/file_io.cc
  common/semantic_class.cc
  estimation/batch_solve.cc
  estimation/factors/gnss_factor.cc
  estimation/factors/imu_factor.cc
  estimation/factors/point_factors.cc
  estimation/factors/spline_observation_factor.cc
  estimation/gnss_inertial.cc
  estimation/gnss_track.cc
  estimation/imu_preintegration.cc
  estimation/marginalization.cc
  eval/bounds.cc
  eval/localization_eval.cc
  eval/map_error_view.cc
  eval/map_eval.cc
  eval/perception_eval.cc
  eval/run_report.cc
  eval/tracking_eval.cc
  eval/world_surfaces.cc
  geometry/catmull_rom.cc
  geometry/curve_projection.cc
  geometry/geodesy.cc
  geometry/ground_plane.cc
  geometry/hungarian.cc
  geometry/mesh.cc
  geometry/point_grid.cc
  geometry/marking_shapes.cc
  geometry/pinhole_camera.cc
  geometry/random.cc
  geometry/se3.cc
  io/csv.cc
  io/glb_builder.cc
  io/dataset.cc
  io/frame_labels.cc
  io/messages.cc
  io/tum.cc
  localization/localization_run.cc
  localization/localization_map.cc
  localization/localizer.cc
  localization/generalized_camera.cc
  localization/point_map_matcher.cc
  localization/map_matcher.cc
  localization/sliding_window.cc
  map/map_codec.cc
  map/map_gltf.cc
  map/map_view.cc
  map/observer_index.cc
  map/semantic_map.cc
  plot/png.cc
  plot/top_view_canvas.cc
  mapping/ground_initialization.cc
  mapping/lane_landmarks.cc
  mapping/mapping_pipeline.cc
  mapping/plane_eval.cc
  mapping/reidentification_eval.cc
  mapping/reidentification.cc
  mapping/semantic_landmarks.cc
  mapping/spline_initialization.cc
  perception/components.cc
  perception/ground_view.cc
  perception/image_resampler.cc
  perception/ground_sign_detector.cc
  perception/image_detector.cc
  perception/pole_detector.cc
  tracking/frame_motion.cc
  tracking/frame_tracker.cc
  tracking/ground_reprojection.cc
  perception/lane_detector.cc
  perception/learned/head_decoder.cc
  perception/learned/head_targets.cc
  perception/learned/training_sample.cc
  perception/point_features.cc
  pointmap/point_map.cc
  pointmap/point_map_builder.cc
)
target_include_directories(semroad_core PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(semroad_core SYSTEM PRIVATE ${GeographicLib_INCLUDE_DIRS})
target_link_libraries(semroad_core PUBLIC Threads::Threads Eigen3::Eigen Ceres::ceres tinygltf_imported opencv_core opencv_imgproc opencv_imgcodecs opencv_features2d opencv_video opencv_calib3d PRIVATE opengv ${GeographicLib_LIBRARIES} yaml-cpp nlohmann_json::nlohmann_json ZLIB::ZLIB)
semroad_precompile_headers(semroad_core)

# The learned detector's network, inference and training (libtorch); its heads' layout, targets,
# decoding and augmentation are in semroad_core, without torch.
if(SEMROAD_WITH_TORCH)
  add_library(semroad_learned
    perception/learned/detection_net.cc
    perception/learned/learned_detector.cc
    perception/learned/trainer.cc
  )
  target_link_libraries(semroad_learned PUBLIC semroad_core ${TORCH_LIBRARIES})
  target_compile_definitions(semroad_learned PRIVATE SEMROAD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_compile_definitions(semroad_learned PUBLIC SEMROAD_WITH_TORCH)
endif()

if(SEMROAD_BUILD_TESTS)
  add_executable(semroad_core_test
    common/parallel_for_test.cc
    geometry/catmull_rom_test.cc
    estimation/factors/factors_test.cc
    estimation/factors/spline_observation_factor_test.cc
    estimation/imu_preintegration_test.cc
    estimation/marginalization_test.cc
    localization/localization_factors_test.cc
    localization/map_matcher_test.cc
    eval/map_error_view_test.cc
    eval/perception_eval_test.cc
    eval/run_report_test.cc
    eval/world_surfaces_test.cc
    perception/components_test.cc
    perception/image_resampler_test.cc
    perception/point_features_test.cc
    geometry/curve_projection_test.cc
    geometry/geodesy_test.cc
    geometry/ground_plane_test.cc
    geometry/hungarian_test.cc
    tracking/frame_tracker_test.cc
    tracking/ground_reprojection_test.cc
    geometry/pinhole_camera_test.cc
    geometry/random_test.cc
    map/map_gltf_test.cc
    map/observer_index_test.cc
    mapping/ground_initialization_test.cc
    mapping/lane_landmarks_test.cc
    mapping/semantic_landmarks_test.cc
    mapping/plane_eval_test.cc
    mapping/reidentification_eval_test.cc
    mapping/reidentification_test.cc
    eval/bounds_test.cc
    map/semantic_map_test.cc
    pointmap/point_map_test.cc
    geometry/se3_test.cc
  )
  target_link_libraries(semroad_core_test PRIVATE semroad_core semroad_test_support GTest::gmock GTest::gtest_main ZLIB::ZLIB)
  semroad_precompile_headers(semroad_core_test <gtest/gtest.h>)
  gtest_discover_tests(semroad_core_test DISCOVERY_TIMEOUT 60)
endif()

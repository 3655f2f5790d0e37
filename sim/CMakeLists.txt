add_library(semroad_sim
  assets/scene_assets.cc
  assets/textures.cc
  oracle/oracle_detector.cc
  oracle/oracle_map.cc
  raycast/labeler.cc
  raycast/label_overlay.cc
  raycast/ray_scene.cc
  render/appearance.cc
  render/camera_sensor.cc
  render/frame_renderer.cc
  render/gl_context.cc
  render/render_mesh.cc
  render/scene_renderer.cc
  render/shaders.cc
  scenario/frame_maker.cc
  scenario/render_job.cc
  scenario/scenario.cc
  scenario/simulate_job.cc
  scenario/world_job.cc
  trajectory/route.cc
  trajectory/traffic.cc
  trajectory/trajectory.cc
  world/gltf_export.cc
  world/ground_truth_io.cc
  world/objects.cc
  world/road_geometry.cc
  world/road_markings.cc
  world/road_network.cc
  world/topview.cc
  world/roadside_objects.cc
  world/world.cc
)
target_link_libraries(semroad_sim
  PUBLIC semroad_core semroad_sensors opencv_core opencv_imgproc opencv_imgcodecs
  PRIVATE tinygltf_imported nlohmann_json::nlohmann_json yaml-cpp PkgConfig::OSMESA embree)
semroad_precompile_headers(semroad_sim)

if(SEMROAD_BUILD_TESTS)
  add_executable(semroad_sim_test
    assets/scene_assets_test.cc
    oracle/oracle_detector_test.cc
    render/render_test.cc
    scenario/scenario_test.cc
    scenario/simulate_job_test.cc
    trajectory/trajectory_test.cc
    world/lane_spline_test.cc
    world/road_geometry_test.cc
    world/world_test.cc
  )
  target_link_libraries(semroad_sim_test PRIVATE semroad_sim semroad_test_support tinygltf_imported GTest::gtest_main)
  semroad_precompile_headers(semroad_sim_test <gtest/gtest.h>)
  gtest_discover_tests(semroad_sim_test DISCOVERY_TIMEOUT 60)
endif()

if(SEMROAD_BUILD_BENCHMARKS)
  add_executable(semroad_sim_benchmark
    render/render_benchmark.cc scenario/localization_benchmark.cc world/lane_spline_benchmark.cc
    world/world_benchmark.cc)
  target_link_libraries(semroad_sim_benchmark PRIVATE semroad_sim benchmark::benchmark benchmark::benchmark_main)
  target_compile_definitions(semroad_sim_benchmark PRIVATE SEMROAD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(SEMROAD_WITH_TORCH)
    target_sources(semroad_sim_benchmark PRIVATE scenario/detector_benchmark.cc)
    target_link_libraries(semroad_sim_benchmark PRIVATE semroad_learned)
  endif()
endif()

add_library(semroad_sim
  world/keypoints.cc
  world/mesh.cc
  world/road_geometry.cc
  world/road_markings.cc
  world/road_network.cc
  world/roadside_objects.cc
  world/world.cc
)
target_link_libraries(semroad_sim PUBLIC semroad_core semroad_sensors)

if(SEMROAD_BUILD_TESTS)
  add_executable(semroad_sim_test
    world/road_geometry_test.cc
    world/world_test.cc
  )
  target_link_libraries(semroad_sim_test PRIVATE semroad_sim GTest::gtest_main)
  gtest_discover_tests(semroad_sim_test DISCOVERY_TIMEOUT 60)
endif()

add_library(semroad_sensors
  rig.cc
)
target_link_libraries(semroad_sensors PUBLIC semroad_core)

if(SEMROAD_BUILD_TESTS)
  add_executable(semroad_sensors_test rig_test.cc)
  target_link_libraries(semroad_sensors_test PRIVATE semroad_sensors GTest::gtest_main)
  gtest_discover_tests(semroad_sensors_test DISCOVERY_TIMEOUT 60)
endif()

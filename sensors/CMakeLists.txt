add_library(semroad_sensors
  allan_deviation.cc
  dataset_writer.cc
  gnss.cc
  imu.cc
  rig.cc
)
target_link_libraries(semroad_sensors PUBLIC semroad_core PRIVATE yaml-cpp)
semroad_precompile_headers(semroad_sensors REUSE_FROM semroad_core)

if(SEMROAD_BUILD_TESTS)
  add_executable(semroad_sensors_test
    dataset_test.cc
    gnss_test.cc
    imu_test.cc
    rig_test.cc
  )
  target_link_libraries(semroad_sensors_test PRIVATE semroad_sensors semroad_test_support GTest::gtest_main)
  semroad_precompile_headers(semroad_sensors_test REUSE_FROM semroad_core_test)
  gtest_discover_tests(semroad_sensors_test DISCOVERY_TIMEOUT 60)
endif()

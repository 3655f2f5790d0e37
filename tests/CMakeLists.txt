# Shared test helpers (header-only).
add_library(semroad_test_support INTERFACE)
target_include_directories(semroad_test_support INTERFACE ${PROJECT_SOURCE_DIR})
target_compile_definitions(semroad_test_support INTERFACE SEMROAD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Under the sanitizers the tests' own files (a third of the sanitized build's compile time) are
# checked by AddressSanitizer only, the code under test by both: UBSan's checks cost as much
# compile time again. Not without ASan: Eigen allocates differently under it (__SANITIZE_ADDRESS__),
# and a matrix allocated in one file and freed in another must agree.
if(SEMROAD_SANITIZE)
  target_compile_options(semroad_test_support INTERFACE -fno-sanitize=undefined)
endif()

# End-to-end checks of the CLI: outputs exist, the glTF validator accepts world.glb, bad input is
# refused with a message.
find_program(NODE_EXECUTABLE node REQUIRED)
add_test(NAME cli_world_outputs_validate
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:semroad> ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/cli_test_out ${NODE_EXECUTABLE})
# The longest test (two minutes under the sanitizers): started first, so that with ctest -j2 it
# runs beside the others rather than alone at the end.
set_tests_properties(cli_world_outputs_validate PROPERTIES COST 1000)

# Tests that drive core through the simulator, one file per stage they test.
add_executable(semroad_stage_test
  perception_test.cc
  tracking_test.cc
  estimation_test.cc
  mapping_test.cc
  mapping_direction_test.cc
  localization_test.cc
)
target_link_libraries(semroad_stage_test PRIVATE semroad_sim semroad_test_support GTest::gtest_main)
semroad_precompile_headers(semroad_stage_test <gtest/gtest.h>)
gtest_discover_tests(semroad_stage_test DISCOVERY_TIMEOUT 60)

# The learned detector (libtorch): the shipped model, training, the model file's errors.
if(SEMROAD_WITH_TORCH)
  add_executable(semroad_learned_test learned_detector_test.cc)
  target_link_libraries(semroad_learned_test PRIVATE semroad_sim semroad_learned semroad_test_support GTest::gtest_main)
  gtest_discover_tests(semroad_learned_test DISCOVERY_TIMEOUT 60)
endif()

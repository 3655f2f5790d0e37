# Fuzz targets of the readers (fuzz_targets.h). Their corpora are replayed as tests in every
# build; with SEMROAD_FUZZ (clang, tools/fuzz.sh) each is also a libFuzzer binary.
add_library(semroad_fuzz_targets fuzz_targets.cc)
target_link_libraries(semroad_fuzz_targets PUBLIC semroad_sim)
target_compile_definitions(semroad_fuzz_targets PRIVATE SEMROAD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(SEMROAD_WITH_TORCH)
  target_link_libraries(semroad_fuzz_targets PUBLIC semroad_learned)
endif()

if(SEMROAD_BUILD_TESTS)
  add_executable(semroad_fuzz_test corpus_test.cc)
  target_link_libraries(semroad_fuzz_test PRIVATE semroad_fuzz_targets semroad_test_support
                                                  GTest::gtest_main)
  gtest_discover_tests(semroad_fuzz_test DISCOVERY_TIMEOUT 60)
endif()

if(SEMROAD_FUZZ)
  set(targets semantic_map:SemanticMapTarget point_map:PointMapTarget
              frame_labels:FrameLabelsTarget scenario:ScenarioTarget bounds:BoundsTarget
              dataset:DatasetTarget)
  if(SEMROAD_WITH_TORCH)
    list(APPEND targets detector_model:DetectorModelTarget)
  endif()
  foreach(pair ${targets})
    string(REPLACE ":" ";" pair ${pair})
    list(GET pair 0 name)
    list(GET pair 1 function)
    add_executable(fuzz_${name} libfuzzer_main.cc)
    target_compile_definitions(fuzz_${name} PRIVATE SEMROAD_FUZZ_TARGET=${function})
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    target_link_libraries(fuzz_${name} PRIVATE semroad_fuzz_targets)
  endforeach()
endif()

# Shared test helpers (header-only).
add_library(semroad_test_support INTERFACE)
target_include_directories(semroad_test_support INTERFACE ${PROJECT_SOURCE_DIR})
target_compile_definitions(semroad_test_support INTERFACE SEMROAD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# End-to-end checks of the CLI: outputs exist, the glTF validator accepts world.glb, bad input is
# refused with a message.
find_program(NODE_EXECUTABLE node REQUIRED)
add_test(NAME cli_world_outputs_validate
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:semroad> ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/cli_test_out ${NODE_EXECUTABLE})
# The longest test (two minutes under the sanitizers): started first, so that with ctest -j2 it
# runs beside the others rather than alone at the end.
set_tests_properties(cli_world_outputs_validate PROPERTIES COST 1000)

# The runtime's own tests: they link libmodels (axo::models, axo::arm) and nothing else of ours,
# so they build and run in the runtime-only build and, cross-compiled, under qemu-arm.
function(axo_runtime_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE axo::arm GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE AXO_TEST_SOURCE_DIR="${AXO_SOURCE_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 120)
endfunction()

axo_runtime_test(runtime_controller_test controller_test.cpp ../allocation_counter.cpp)
axo_runtime_test(arm_protocol_test arm_protocol_test.cpp)
axo_runtime_test(arm_program_test arm_program_test.cpp ../allocation_counter.cpp)
axo_runtime_test(pack_layer_test pack_layer_test.cpp)

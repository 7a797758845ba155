# libarm's own tests: they link axo::arm (and beneath it axo::models) and nothing else of ours,
# so they build and run in the runtime-only build and, cross-compiled, under qemu-arm.
function(axo_arm_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE axo::arm GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${AXO_SOURCE_DIR}/tests)
  target_compile_definitions(${name} PRIVATE AXO_TEST_SOURCE_DIR="${AXO_SOURCE_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 120)
endfunction()

axo_arm_test(arm_protocol_test arm_protocol_test.cpp)
axo_arm_test(arm_program_test arm_program_test.cpp ../support/allocation_counter.cpp)

# The runtime's own tests: they link libmodels (axo::models) and nothing else of ours, so they
# build and run in the runtime-only build and, cross-compiled, under qemu-arm. (runtime_test,
# estimator_test and runtime_soak_test drive the runtime with libident's simulated wearer and
# lab: tests/CMakeLists.txt builds them in the full build only.)
function(axo_runtime_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE axo::models GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${AXO_SOURCE_DIR}/tests)
  target_compile_definitions(${name} PRIVATE AXO_TEST_SOURCE_DIR="${AXO_SOURCE_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 120)
endfunction()

axo_runtime_test(runtime_controller_test controller_test.cpp ../support/allocation_counter.cpp)
axo_runtime_test(pack_layer_test pack_layer_test.cpp)

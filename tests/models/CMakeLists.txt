# libmodels' own tests: they link axo::models and nothing else of ours (no libident, Ceres, NLopt
# or SUNDIALS), so they build and run in the runtime-only build and, cross-compiled, under
# qemu-arm. Golden vectors are read from AXO_SHARED_DIR (tests skip, saying why, when absent).
function(axo_models_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE axo::models GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${AXO_SOURCE_DIR}/tests)
  target_compile_definitions(${name} PRIVATE AXO_TEST_SHARED_DIR="${AXO_SHARED_DIR}"
                                             AXO_TEST_SOURCE_DIR="${AXO_SOURCE_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 120)
endfunction()

axo_models_test(models_test friction_test.cpp arm_dynamics_test.cpp misc_test.cpp)
axo_models_test(muscle_models_test muscle_test.cpp)

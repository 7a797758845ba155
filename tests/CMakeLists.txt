include(GoogleTest)

# The tests mirror the libraries: models/, runtime/ and arm/ (libmodels and libarm, also built
# alone by the runtime-only build), ident/<folder>/ (libident's folders), apps/ (the commands end
# to end), docs/; support/ holds the helpers every suite shares (included as "support/...").
function(axo_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE axo::ident GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${AXO_SOURCE_DIR}/tests)
  target_compile_definitions(${name} PRIVATE
    AXO_TEST_SHARED_DIR="${AXO_SHARED_DIR}" AXO_TEST_SOURCE_DIR="${AXO_SOURCE_DIR}"
    AXO_TEST_BINARY_DIR="${CMAKE_BINARY_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 ${AXO_TEST_PROPERTIES})
endfunction()

add_subdirectory(models)
axo_test(fourier_resample_test ident/muscle/fourier_resample_test.cpp)
axo_test(simulation_test ident/sim/simulation_test.cpp)
axo_test(readers_test ident/io/readers_test.cpp)
axo_test(real_logs_test ident/io/real_logs_test.cpp)
axo_test(dataset_test ident/synth/dataset_test.cpp)
axo_test(motor_fit_test ident/motor/motor_fit_test.cpp)
axo_test(motor_offset_recovery_test ident/motor/motor_offset_recovery_test.cpp)
axo_test(log_screening_test ident/motor/log_screening_test.cpp)
axo_test(log_intake_test ident/motor/log_intake_test.cpp)
add_dependencies(log_intake_test axo-fit-motor)
axo_test(motor_fit_real_logs_test ident/motor/motor_fit_real_logs_test.cpp)
axo_test(cli_test apps/cli_test.cpp)
add_dependencies(cli_test axo-fit-motor axo-inspect axo-simulate)

# clang-format on everything: a test fails when any source file is not formatted.
find_program(CLANG_FORMAT clang-format)
if(CLANG_FORMAT)
  file(GLOB_RECURSE AXO_FORMATTED_SOURCES CONFIGURE_DEPENDS
       ${AXO_SOURCE_DIR}/apps/*.cpp ${AXO_SOURCE_DIR}/apps/*.hpp ${AXO_SOURCE_DIR}/bench/*.cpp
       ${AXO_SOURCE_DIR}/fuzz/*.cpp ${AXO_SOURCE_DIR}/tests/*.cpp ${AXO_SOURCE_DIR}/tests/*.hpp ${AXO_SOURCE_DIR}/libident/*.cpp ${AXO_SOURCE_DIR}/libident/*.hpp
       ${AXO_SOURCE_DIR}/libmodels/*.cpp ${AXO_SOURCE_DIR}/libmodels/*.hpp
       ${AXO_SOURCE_DIR}/libarm/*.cpp ${AXO_SOURCE_DIR}/libarm/*.hpp)
  add_test(NAME clang_format
           COMMAND ${CLANG_FORMAT} --dry-run -Werror --style=file ${AXO_FORMATTED_SOURCES}
           WORKING_DIRECTORY ${AXO_SOURCE_DIR})
endif()
axo_test(runtime_test runtime/runtime_test.cpp)
axo_test(estimator_test runtime/estimator_test.cpp support/allocation_counter.cpp)
axo_test(wearer_session_test ident/synth/wearer_session_test.cpp)
axo_test(validate_test ident/validate/validate_test.cpp)
axo_test(verdict_explanation_test ident/validate/verdict_explanation_test.cpp)
add_dependencies(validate_test axo-validate axo-fit-motor)
axo_test(particle_swarm_test ident/optim/particle_swarm_test.cpp)
axo_test(worker_pool_test ident/run/worker_pool_test.cpp)
axo_test(muscle_prior_test ident/muscle/muscle_prior_test.cpp)
axo_test(kincom_zero_readings_test ident/muscle/kincom_zero_readings_test.cpp)
axo_test(held_out_wearers_test ident/synth/held_out_wearers_test.cpp)
axo_test(cma_es_test ident/optim/cma_es_test.cpp)
axo_test(box_least_squares_test ident/optim/box_least_squares_test.cpp)
axo_test(optimizer_interface_test ident/optim/optimizer_interface_test.cpp)
axo_test(library_entry_points_test ident/library_entry_points_test.cpp)
axo_test(muscle_calibration_test ident/muscle/muscle_calibration_test.cpp)
axo_test(muscle_objective_test ident/muscle/muscle_objective_test.cpp)
axo_test(muscle_recovery_test ident/muscle/muscle_recovery_test.cpp)
axo_test(muscle_polish_test ident/muscle/muscle_polish_test.cpp)
axo_test(fit_muscle_cli_test apps/fit_muscle_cli_test.cpp)
add_dependencies(fit_muscle_cli_test axo-fit-muscle)
# axo-fit-muscle under mpirun: where Open MPI is installed (libident/CMakeLists.txt).
if(TARGET axo_ident_mpi AND MPIEXEC_EXECUTABLE)
  axo_test(fit_muscle_mpi_test apps/fit_muscle_mpi_test.cpp)
  target_compile_definitions(fit_muscle_mpi_test PRIVATE AXO_TEST_MPIEXEC="${MPIEXEC_EXECUTABLE}")
  add_dependencies(fit_muscle_mpi_test axo-fit-muscle)
endif()
axo_test(pack_signature_test apps/pack_signature_test.cpp)
add_dependencies(pack_signature_test axo-pack)
axo_test(runtime_soak_test runtime/runtime_soak_test.cpp support/allocation_counter.cpp)
axo_test(bad_input_matrix_test apps/bad_input_matrix_test.cpp)
add_dependencies(bad_input_matrix_test axo-fit-muscle axo-fit-motor axo-inspect)
# The end-to-end tests time real deadlines (zero current within 50 ms of silence): each runs alone,
# not beside the CPU-heavy calibration tests.
set(AXO_TEST_PROPERTIES PROPERTIES RUN_SERIAL TRUE)
axo_test(arm_e2e_test apps/arm_e2e_test.cpp)
axo_test(poor_packs_test apps/poor_packs_test.cpp)
axo_test(session_checks_test apps/session_checks_test.cpp)
add_dependencies(session_checks_test axo-fit-muscle)
add_dependencies(poor_packs_test axo-fit-motor axo-fit-muscle axo-arm)
axo_test(pack_quality_test ident/base/pack_quality_test.cpp)
unset(AXO_TEST_PROPERTIES)
add_dependencies(arm_e2e_test axo-arm axo-simulate axo-pack)
axo_test(controller_sim_test ident/scenarios/controller_sim_test.cpp)
add_dependencies(controller_sim_test axo-controller-sim)
add_subdirectory(runtime)
add_subdirectory(arm)
# Ctrl-C within a second is a deadline: these run alone, not beside the CPU-heavy tests.
set(AXO_TEST_PROPERTIES PROPERTIES RUN_SERIAL TRUE)
axo_test(stop_and_resume_test apps/stop_and_resume_test.cpp)
unset(AXO_TEST_PROPERTIES)
add_dependencies(stop_and_resume_test axo-fit-muscle axo-bench)
axo_test(exit_codes_test apps/exit_codes_test.cpp)
axo_test(inputs_are_kept_test apps/inputs_are_kept_test.cpp)
axo_test(help_names_the_method_test apps/help_names_the_method_test.cpp)
axo_test(one_run_per_output_test apps/one_run_per_output_test.cpp)
add_dependencies(one_run_per_output_test axo-fit-motor axo-fit-muscle)
add_dependencies(help_names_the_method_test axo-fit-motor axo-fit-muscle)
add_dependencies(inputs_are_kept_test axo-fit-muscle axo-fit-motor axo-validate)
axo_test(progress_and_checkpoint_test ident/run/progress_and_checkpoint_test.cpp)
add_dependencies(exit_codes_test axo-fit-muscle axo-fit-motor axo-validate axo-pack axo-inspect
                 axo-simulate axo-controller-sim axo-bench axo-arm)
axo_test(docs_tables_test docs/docs_tables_test.cpp)

# The documentation cannot point nowhere, and its guides run.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  set(AXO_DOCS_TESTS ${AXO_SOURCE_DIR}/tests/docs)
  add_test(NAME docs_links COMMAND ${Python3_EXECUTABLE} ${AXO_DOCS_TESTS}/check_docs.py links
                                   ${AXO_SOURCE_DIR})
  add_test(NAME docs_help_references
           COMMAND ${Python3_EXECUTABLE} ${AXO_DOCS_TESTS}/check_docs.py help ${AXO_SOURCE_DIR}
                   ${CMAKE_BINARY_DIR})
  if(TARGET docs)
    add_test(NAME docs_site
             COMMAND sh -c "\"${CMAKE_COMMAND}\" --build \"${CMAKE_BINARY_DIR}\" --target docs && \"${Python3_EXECUTABLE}\" \"${AXO_DOCS_TESTS}/check_docs.py\" site \"${AXO_SITE_DIR}\"")
    set_tests_properties(docs_site PROPERTIES FIXTURES_SETUP docs_site_built)
    add_test(NAME docs_site_in_a_browser
             COMMAND ${Python3_EXECUTABLE} ${AXO_DOCS_TESTS}/check_docs.py browser ${AXO_SITE_DIR})
    set_tests_properties(docs_site_in_a_browser PROPERTIES FIXTURES_REQUIRED docs_site_built
                         SKIP_RETURN_CODE 77)
  endif()
  # The guides' test itself: a quoted figure that no longer matches its run, and a hedged one,
  # each fail it with the reason named.
  foreach(fixture changed-figure hedged-figure)
    add_test(NAME docs_guide_check_refuses_a_${fixture}
             COMMAND ${Python3_EXECUTABLE} ${AXO_DOCS_TESTS}/run_guide.py
                     ${AXO_DOCS_TESTS}/fixtures/${fixture}.md ${AXO_SOURCE_DIR} ${CMAKE_BINARY_DIR})
  endforeach()
  set_tests_properties(docs_guide_check_refuses_a_changed-figure PROPERTIES
    PASS_REGULAR_EXPRESSION "reads 0.2322, the guide says 0.18 ± 0.02")
  set_tests_properties(docs_guide_check_refuses_a_hedged-figure PROPERTIES
    PASS_REGULAR_EXPRESSION "a hedged figure 'about 2'")
  file(GLOB AXO_GUIDES CONFIGURE_DEPENDS ${AXO_SOURCE_DIR}/docs/guides/*.md)
  foreach(guide ${AXO_GUIDES})
    get_filename_component(name ${guide} NAME_WE)
    add_test(NAME docs_guide_${name}
             COMMAND ${Python3_EXECUTABLE} ${AXO_DOCS_TESTS}/run_guide.py ${guide} ${AXO_SOURCE_DIR}
                     ${CMAKE_BINARY_DIR})
    # The guides drive real deadlines (the arm at 200 Hz, Ctrl-C) and heavy calibrations: alone.
    set_tests_properties(docs_guide_${name} PROPERTIES RUN_SERIAL TRUE TIMEOUT 900)
  endforeach()
endif()

# The axo Python module: pytest over the same truths as the C++ tests, one CTest entry
# per file. Needs Debian's python3-pytest and python3-numpy (scripts/setup.sh).
if(TARGET _axo)
  file(GLOB AXO_PYTHON_TESTS CONFIGURE_DEPENDS ${AXO_SOURCE_DIR}/tests/python/test_*.py)
  foreach(t ${AXO_PYTHON_TESTS})
    get_filename_component(name ${t} NAME_WE)
    add_test(NAME python_${name}
             COMMAND ${AXO_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${t}
             WORKING_DIRECTORY ${AXO_SOURCE_DIR}/tests/python)
    set_tests_properties(python_${name} PROPERTIES ENVIRONMENT
      "PYTHONPATH=${AXO_PYTHON_DIR};AXO_SOURCE_DIR=${AXO_SOURCE_DIR};AXO_SHARED_DIR=${AXO_SHARED_DIR};AXO_FIT_MUSCLE=$<TARGET_FILE:axo-fit-muscle>;AXO_APPS_DIR=$<TARGET_FILE_DIR:axo-fit-muscle>;PYTHONDONTWRITEBYTECODE=1")
  endforeach()
  add_test(NAME python_example_fit_and_calibrate
           COMMAND ${AXO_PYTHON_EXECUTABLE} ${AXO_SOURCE_DIR}/examples/fit_and_calibrate.py
                   --out ${CMAKE_BINARY_DIR}/examples-out)
  set_tests_properties(python_example_fit_and_calibrate PROPERTIES ENVIRONMENT
    "PYTHONPATH=${AXO_PYTHON_DIR};MPLBACKEND=Agg;PYTHONDONTWRITEBYTECODE=1")
endif()

# Floors only point down: no include of a folder on a floor above (docs/design/architecture.md).
if(Python3_Interpreter_FOUND)
  add_test(NAME layering COMMAND ${Python3_EXECUTABLE} ${AXO_SOURCE_DIR}/scripts/check_layering.py
                                 ${AXO_SOURCE_DIR})
endif()
# No function outside the tests over 80 statements (.clang-tidy, readability-function-size),
# checked by clang-tidy over this build's compile database.
add_test(NAME function_size COMMAND bash ${AXO_SOURCE_DIR}/scripts/check_function_size.sh
                                    ${AXO_SOURCE_DIR} ${CMAKE_BINARY_DIR})
set_tests_properties(function_size PROPERTIES TIMEOUT 1200)
# The repository's text speaks of the code: no session, stop or issue numbers in tracked files.
add_test(NAME history_words COMMAND bash ${AXO_SOURCE_DIR}/scripts/check_history_words.sh
                                    ${AXO_SOURCE_DIR})

# No executable or library loads libraries from where it is run: no RUNPATH or RPATH with an
# empty or relative entry (the loader takes an empty one for the working directory). Every ELF file
# of the build tree (commands, tests, benchmarks, the Python module); scripts/install_check.sh
# checks the installed tree the same way.
find_program(AXO_READELF readelf)
if(AXO_READELF)
  add_test(NAME no_relative_runpath
           COMMAND bash ${AXO_SOURCE_DIR}/scripts/check_runpath.sh ${AXO_READELF}
                   ${CMAKE_BINARY_DIR}/apps ${CMAKE_BINARY_DIR}/bench ${CMAKE_BINARY_DIR}/tests
                   ${CMAKE_BINARY_DIR}/python)
  # ... and the check finds one: a program linked with the RUNPATH "/usr/lib:" (an empty entry).
  add_test(NAME no_relative_runpath_finds_an_empty_entry
           COMMAND sh -c "printf 'int main(void){return 0;}' | ${CMAKE_C_COMPILER} -x c - -o \"$0\" -Wl,--enable-new-dtags,-rpath,/usr/lib: && bash \"$1\" \"$2\" \"$0\""
                   ${CMAKE_BINARY_DIR}/planted-runpath ${AXO_SOURCE_DIR}/scripts/check_runpath.sh
                   ${AXO_READELF})
  set_tests_properties(no_relative_runpath_finds_an_empty_entry PROPERTIES
    PASS_REGULAR_EXPRESSION "planted-runpath: RUNPATH '/usr/lib:' has the entry ''")
endif()

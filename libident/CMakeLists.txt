# libident: the offline side, in folders by concern (headers in include/axo/ident/<folder>/ mirror
# src/<folder>/): io/ readers, writers, CSV, schema; sim/ CVODES and the joint, arm and plant
# simulations; synth/ the simulated lab and wearer; motor/ joint and arm fits; muscle/ the
# calibration; optim/ the optimizers; validate/ pack validation and reports; run/ interrupts and
# progress. Ceres, NLopt and SUNDIALS are private: no public header includes them.
add_library(axo_ident
  src/base/pack_quality.cpp
  src/base/residual_correlation.cpp
  src/io/atomic_file.cpp
  src/io/controller_log.cpp
  src/io/file_summary.cpp
  src/io/input_error.cpp
  src/io/input_log.cpp
  src/io/json_field_line.cpp
  src/io/json_schema_check.cpp
  src/io/kincom_export.cpp
  src/io/log_summary.cpp
  src/io/number_text.cpp
  src/io/motor_log.cpp
  src/io/myo_log.cpp
  src/io/numeric_csv.cpp
  src/io/output_guard.cpp
  src/io/output_lock.cpp
  src/io/pack_file.cpp
  src/io/provenance.cpp
  src/io/session_manifest.cpp
  src/io/value_checks.cpp
  src/motor/arm_pack.cpp
  src/motor/arm_records.cpp
  src/motor/arm_refit.cpp
  src/motor/current_reconstruction.cpp
  src/motor/log_intake.cpp
  src/motor/log_screening.cpp
  src/motor/joint_identity_check.cpp
  src/motor/joint_motor_fit.cpp
  src/motor/joint_records.cpp
  src/motor/motor_fit_config.cpp
  src/motor/motor_fit_run.cpp
  src/motor/motor_pack.cpp
  src/muscle/calibration_checkpoint.cpp
  src/muscle/calibration_distributed.cpp
  src/muscle/calibration_settings.cpp
  src/muscle/calibration_start.cpp
  src/muscle/fourier_resample.cpp
  src/muscle/kincom_alignment.cpp
  src/muscle/kincom_zero_readings.cpp
  src/muscle/muscle_calibration.cpp
  src/muscle/muscle_calibration_run.cpp
  src/muscle/muscle_exercise_model.cpp
  src/muscle/muscle_fit_config.cpp
  src/muscle/muscle_objective.cpp
  src/muscle/muscle_objective_kernel.cpp
  src/muscle/muscle_pack.cpp
  src/muscle/muscle_optimizer_adaptor.cpp
  src/muscle/muscle_polish.cpp
  src/muscle/muscle_prior.cpp
  src/muscle/session_calibration.cpp
  src/muscle/session_checks.cpp
  src/optim/box_least_squares.cpp
  src/optim/ceres_statistics.cpp
  src/optim/solver_logging.cpp
  src/optim/cma_es.cpp
  src/optim/least_squares_polish.cpp
  src/optim/methods.cpp
  src/optim/nlopt_cobyla.cpp
  src/optim/optimizer.cpp
  src/optim/particle_swarm.cpp
  src/optim/problem.cpp
  src/run/interrupt.cpp
  src/run/progress_meter.cpp
  src/run/worker_pool.cpp
  src/scenarios/scenario_checks.cpp
  src/scenarios/scenario_harness.cpp
  src/scenarios/scenario_report.cpp
  src/scenarios/scenario_table.cpp
  src/sim/arm_plant.cpp
  src/sim/arm_simulation.cpp
  src/sim/cvodes_integrator.cpp
  src/sim/joint_simulation.cpp
  src/sim/measurement_model.cpp
  src/sim/sim_arm_link.cpp
  src/synth/bundled_dataset.cpp
  src/synth/emg_replay.cpp
  src/synth/escon_board_emulator.cpp
  src/synth/excitation_signals.cpp
  src/synth/held_out_wearers.cpp
  src/synth/simulated_wearer.cpp
  src/synth/synthetic_lab.cpp
  src/synth/synthetic_session.cpp
  src/validate/pack_validation.cpp
  src/validate/svg_plot.cpp
  src/validate/validation_report.cpp
  src/validate/verdict_explanation.cpp
  src/validate/validation_series.cpp
)
add_library(axo::ident ALIAS axo_ident)
# The calibration kernel is built for this machine's vector unit (AVX-512 here): binaries built
# with it on are for the machine that built them. Off: portable, about 3x slower calibration.
option(AXO_NATIVE_KERNEL "Build the muscle-objective kernel with -march=native" ON)
if(AXO_NATIVE_KERNEL)
  set_source_files_properties(src/muscle/muscle_objective_kernel.cpp PROPERTIES COMPILE_OPTIONS "-march=native")
endif()
# The tools' defaults are the JSON files in configs/, compiled in (one place per fact).
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${AXO_SOURCE_DIR}/configs/fit-motor.json)
file(READ ${AXO_SOURCE_DIR}/configs/fit-motor.json AXO_FIT_MOTOR_JSON)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${AXO_SOURCE_DIR}/configs/fit-muscle.json)
file(READ ${AXO_SOURCE_DIR}/configs/fit-muscle.json AXO_FIT_MUSCLE_JSON)
configure_file(src/default_configs.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/default_configs.cpp @ONLY)
target_sources(axo_ident PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/default_configs.cpp)
target_compile_definitions(axo_ident PUBLIC AXO_VERSION="${PROJECT_VERSION}")
# The report links into this build tree's documentation site when it was built (docs/).
set_property(SOURCE src/validate/validation_report.cpp APPEND PROPERTY COMPILE_DEFINITIONS
             AXO_BUILD_SITE_DIR="${CMAKE_BINARY_DIR}/site")
target_include_directories(axo_ident PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                             $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(axo_ident PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_include_directories(axo_ident SYSTEM PRIVATE ${FCCP_INCLUDE_DIR} ${VALIJSON_INCLUDE_DIR})
target_link_libraries(axo_ident PUBLIC axo::models axo::arm
                                PRIVATE Ceres::ceres NLopt::nlopt_cxx TBB::tbb SUNDIALS::cvodes_shared SUNDIALS::nvecserial_shared)

# The multistart across an MPI job (axo-fit-muscle under mpirun): only where Open MPI is installed
# (libopenmpi-dev); without it nothing else changes.
option(AXO_WITH_MPI "Spread axo-fit-muscle's starts over MPI processes when MPI is found" ON)
if(AXO_WITH_MPI)
  find_package(MPI COMPONENTS C QUIET)
endif()
if(AXO_WITH_MPI AND MPI_C_FOUND)
  add_library(axo_ident_mpi STATIC src/run/mpi_start_distribution.cpp)
  target_link_libraries(axo_ident_mpi PUBLIC axo_ident PRIVATE MPI::MPI_C)
  # The C API only: no deprecated C++ bindings (Open MPI and MPICH add them to C++ otherwise).
  target_compile_definitions(axo_ident_mpi PRIVATE OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
  message(STATUS "axo-fit-muscle: multistart over MPI (${MPI_C_LIBRARY_NAMES} ${MPI_C_VERSION})")
else()
  message(STATUS "axo-fit-muscle: MPI not found or off: single-process multistart only")
endif()

# Installed into the package axo (top-level CMakeLists): find_package(axo) gives axo::ident.
set_target_properties(axo_ident PROPERTIES EXPORT_NAME ident)
install(TARGETS axo_ident EXPORT axo_targets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/axo DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

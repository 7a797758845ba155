# libident: the offline side. Readers, simulation, (later) fitting and reports.
add_library(axo_ident
  src/arm_plant.cpp
  src/arm_refit.cpp
  src/arm_simulation.cpp
  src/atomic_file.cpp
  src/bundled_dataset.cpp
  src/cma_es.cpp
  src/controller_log.cpp
  src/controller_scenarios.cpp
  src/cvodes_integrator.cpp
  src/escon_board_emulator.cpp
  src/excitation_signals.cpp
  src/fourier_resample.cpp
  src/input_error.cpp
  src/input_log.cpp
  src/interrupt.cpp
  src/joint_simulation.cpp
  src/joint_motor_fit.cpp
  src/json_schema_check.cpp
  src/kincom_alignment.cpp
  src/kincom_export.cpp
  src/log_summary.cpp
  src/log_writers.cpp
  src/measurement_model.cpp
  src/motor_pack.cpp
  src/muscle_calibration.cpp
  src/muscle_calibration_run.cpp
  src/muscle_exercise_model.cpp
  src/muscle_objective.cpp
  src/muscle_objective_kernel.cpp
  src/muscle_pack.cpp
  src/muscle_polish.cpp
  src/motor_fit_config.cpp
  src/motor_log.cpp
  src/myo_log.cpp
  src/progress_meter.cpp
  src/provenance.cpp
  src/numeric_csv.cpp
  src/pack_validation.cpp
  src/parameter_estimate.cpp
  src/particle_swarm.cpp
  src/session_manifest.cpp
  src/sim_arm_link.cpp
  src/simulated_wearer.cpp
  src/svg_plot.cpp
  src/synthetic_lab.cpp
  src/synthetic_session.cpp
  src/validation_report.cpp
  src/value_checks.cpp
)
add_library(axo::ident ALIAS axo_ident)
# The calibration kernel is built for this machine's vector unit (AVX-512 here): binaries built
# with it on are for the machine that built them. Off: portable, about 3x slower calibration.
option(AXO_NATIVE_KERNEL "Build the muscle-objective kernel with -march=native" ON)
if(AXO_NATIVE_KERNEL)
  set_source_files_properties(src/muscle_objective_kernel.cpp PROPERTIES COMPILE_OPTIONS "-march=native")
endif()
# The tools' defaults are the JSON files in configs/, compiled in (one place per fact).
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${AXO_SOURCE_DIR}/configs/fit-motor.json)
file(READ ${AXO_SOURCE_DIR}/configs/fit-motor.json AXO_FIT_MOTOR_JSON)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${AXO_SOURCE_DIR}/configs/fit-muscle.json)
file(READ ${AXO_SOURCE_DIR}/configs/fit-muscle.json AXO_FIT_MUSCLE_JSON)
configure_file(src/default_configs.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/default_configs.cpp @ONLY)
target_sources(axo_ident PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/default_configs.cpp)
target_compile_definitions(axo_ident PUBLIC AXO_VERSION="${PROJECT_VERSION}")
target_include_directories(axo_ident PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(axo_ident SYSTEM PRIVATE ${FCCP_INCLUDE_DIR} ${VALIJSON_INCLUDE_DIR})
target_link_libraries(axo_ident PUBLIC axo::models axo::arm Ceres::ceres NLopt::nlopt_cxx
                                PRIVATE SUNDIALS::cvodes_shared SUNDIALS::nvecserial_shared)

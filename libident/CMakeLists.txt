# libident: the offline side. Readers, simulation, (later) fitting and reports.
add_library(axo_ident
  src/arm_simulation.cpp
  src/atomic_file.cpp
  src/bundled_dataset.cpp
  src/controller_log.cpp
  src/cvodes_integrator.cpp
  src/excitation_signals.cpp
  src/input_error.cpp
  src/input_log.cpp
  src/joint_simulation.cpp
  src/json_schema_check.cpp
  src/kincom_export.cpp
  src/log_summary.cpp
  src/log_writers.cpp
  src/measurement_model.cpp
  src/motor_log.cpp
  src/myo_log.cpp
  src/provenance.cpp
  src/numeric_csv.cpp
  src/session_manifest.cpp
  src/synthetic_lab.cpp
  src/value_checks.cpp
)
add_library(axo::ident ALIAS axo_ident)
target_compile_definitions(axo_ident PRIVATE AXO_VERSION="${PROJECT_VERSION}")
target_include_directories(axo_ident PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(axo_ident SYSTEM PRIVATE ${FCCP_INCLUDE_DIR} ${VALIJSON_INCLUDE_DIR})
target_link_libraries(axo_ident PUBLIC axo::models
                                PRIVATE SUNDIALS::cvodes_shared SUNDIALS::nvecserial_shared)

# libident: the offline side. Readers, simulation, (later) fitting and reports.
add_library(axo_ident
  src/arm_simulation.cpp
  src/controller_log.cpp
  src/cvodes_integrator.cpp
  src/input_error.cpp
  src/input_log.cpp
  src/joint_simulation.cpp
  src/json_schema_check.cpp
  src/kincom_export.cpp
  src/motor_log.cpp
  src/myo_log.cpp
  src/numeric_csv.cpp
  src/session_manifest.cpp
  src/value_checks.cpp
)
add_library(axo::ident ALIAS axo_ident)
target_include_directories(axo_ident PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(axo_ident SYSTEM PRIVATE ${FCCP_INCLUDE_DIR} ${VALIJSON_INCLUDE_DIR})
target_link_libraries(axo_ident PUBLIC axo::models
                                PRIVATE SUNDIALS::cvodes_shared SUNDIALS::nvecserial_shared)
# GCC 12 reports a false -Wrestrict inside valijson's json_pointer (GCC bug 105329); only there.
set_source_files_properties(src/json_schema_check.cpp PROPERTIES COMPILE_OPTIONS -Wno-restrict)

# Fuzz targets: every reader of docs/reference/formats.md and the pack loaders, fed arbitrary bytes
# through the same entry points the tools use, under libFuzzer with AddressSanitizer and
# UndefinedBehaviorSanitizer. Clang only; built when AXO_FUZZ is ON (scripts/fuzz.sh), never in
# the normal build. Only the reader and pack sources are compiled here (no Ceres, no SUNDIALS).
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "AXO_FUZZ needs clang (CXX=clang++); scripts/fuzz.sh sets it up")
endif()
set(AXO_SAN -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
add_library(axo_fuzz_code STATIC
  ${AXO_SOURCE_DIR}/libident/src/io/input_error.cpp
  ${AXO_SOURCE_DIR}/libident/src/io/numeric_csv.cpp
  ${AXO_SOURCE_DIR}/libident/src/io/value_checks.cpp
  ${AXO_SOURCE_DIR}/libident/src/io/motor_log.cpp
  ${AXO_SOURCE_DIR}/libident/src/io/input_log.cpp
  ${AXO_SOURCE_DIR}/libident/src/io/controller_log.cpp
  ${AXO_SOURCE_DIR}/libident/src/io/myo_log.cpp
  ${AXO_SOURCE_DIR}/libident/src/io/kincom_export.cpp
  ${AXO_SOURCE_DIR}/libident/src/io/session_manifest.cpp
  ${AXO_SOURCE_DIR}/libident/src/io/json_schema_check.cpp
  ${AXO_SOURCE_DIR}/libident/src/io/json_field_line.cpp
  ${AXO_SOURCE_DIR}/libident/src/io/provenance.cpp
  ${AXO_SOURCE_DIR}/libident/src/io/pack_file.cpp
  ${AXO_SOURCE_DIR}/libident/src/io/number_text.cpp
  ${AXO_SOURCE_DIR}/libarm/src/arm_link_config.cpp
  ${AXO_SOURCE_DIR}/libarm/src/arm_log_format.cpp
  ${AXO_SOURCE_DIR}/libarm/src/emg_source.cpp
  ${AXO_SOURCE_DIR}/libarm/src/escon_protocol.cpp
  ${AXO_SOURCE_DIR}/libarm/src/trajectory_check.cpp
  ${AXO_SOURCE_DIR}/libarm/src/trajectory_file.cpp
  ${AXO_SOURCE_DIR}/libarm/src/e3_protocol.cpp
  ${AXO_SOURCE_DIR}/libmodels/src/pack/motor_parameters.cpp
  ${AXO_SOURCE_DIR}/libmodels/src/pack/muscle_parameters.cpp
  ${AXO_SOURCE_DIR}/libmodels/src/pack/pack_checksum.cpp
  ${AXO_SOURCE_DIR}/libmodels/src/pack/pack_envelope.cpp
  ${AXO_SOURCE_DIR}/libmodels/src/pack/pack_signature.cpp
  ${AXO_SOURCE_DIR}/libmodels/src/butterworth.cpp
  ${AXO_SOURCE_DIR}/libmodels/src/emg_chain.cpp
  ${AXO_SOURCE_DIR}/libmodels/src/hill_muscle.cpp
  ${AXO_SOURCE_DIR}/libmodels/src/muscle_geometry.cpp
  ${AXO_SOURCE_DIR}/libmodels/src/muscle_torque_model.cpp
  ${AXO_SOURCE_DIR}/libmodels/src/runtime/arm_runtime_config.cpp
  ${AXO_SOURCE_DIR}/libmodels/src/runtime/muscle_runtime_config.cpp
  ${AXO_SOURCE_DIR}/libmodels/src/runtime/reference_generators.cpp
)
target_compile_options(axo_fuzz_code PUBLIC ${AXO_SAN} -fsanitize=fuzzer-no-link -g -O1)
target_compile_definitions(axo_fuzz_code PUBLIC AXO_VERSION="${PROJECT_VERSION}" CSV_IO_NO_THREAD)
target_include_directories(axo_fuzz_code PUBLIC ${AXO_SOURCE_DIR}/libident/include
                                                ${AXO_SOURCE_DIR}/libmodels/include
                                                ${AXO_SOURCE_DIR}/libarm/include)
target_include_directories(axo_fuzz_code SYSTEM PRIVATE ${FCCP_INCLUDE_DIR} ${VALIJSON_INCLUDE_DIR})
target_link_libraries(axo_fuzz_code PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
                                           PkgConfig::SODIUM Threads::Threads)
file(READ ${AXO_SOURCE_DIR}/configs/arm-link.json AXO_ARM_LINK_JSON)
configure_file(${AXO_SOURCE_DIR}/libarm/src/default_arm_link.cpp.in
               ${CMAKE_CURRENT_BINARY_DIR}/default_arm_link.cpp @ONLY)
target_sources(axo_fuzz_code PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/default_arm_link.cpp)
foreach(t motor_log input_log controller_log myo_emg myo_imu kincom_export session_manifest pack
          escon_stream link_config trajectory emg_row)
  add_executable(fuzz_${t} fuzz_readers.cpp)
  string(TOUPPER ${t} T)
  target_compile_definitions(fuzz_${t} PRIVATE AXO_FUZZ_${T})
  target_link_libraries(fuzz_${t} PRIVATE axo_fuzz_code)
  target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer ${AXO_SAN})
endforeach()

# libmodels: the physics and the on-arm runtime. Deployable: Eigen, nlohmann-json and libsodium only.
add_library(axo_models
  src/butterworth.cpp
  src/emg_chain.cpp
  src/hill_muscle.cpp
  src/muscle_geometry.cpp
  src/muscle_torque_model.cpp
  src/nmse.cpp
  src/pack/muscle_parameters.cpp
  src/pack/pack_checksum.cpp
  src/pack/pack_envelope.cpp
  src/pack/motor_parameters.cpp
  src/pack/pack_signature.cpp
  src/runtime/arm_runtime_config.cpp
  src/runtime/computed_torque_controller.cpp
  src/runtime/muscle_runtime_config.cpp
  src/runtime/torque_estimator.cpp
  src/runtime/reference_generators.cpp
)
add_library(axo::models ALIAS axo_models)
target_include_directories(axo_models PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                             $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(axo_models PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
                                 PRIVATE PkgConfig::SODIUM)

# axo_arm: the program side of the runtime that talks to the arm's I/O (serial links, the control
# loop, the log writer). Linux/POSIX; still only Eigen, nlohmann-json and libsodium beneath it.
add_library(axo_arm
  src/arm/arm_link_config.cpp
  src/arm/arm_log_format.cpp
  src/arm/arm_log_writer.cpp
  src/arm/arm_program.cpp
  src/arm/arm_signals.cpp
  src/arm/arm_supervisor.cpp
  src/arm/e3_link.cpp
  src/arm/e3_protocol.cpp
  src/arm/emg_source.cpp
  src/arm/escon_link.cpp
  src/arm/escon_protocol.cpp
  src/arm/json_file.cpp
  src/arm/serial_port.cpp
  src/arm/trajectory_check.cpp
  src/arm/trajectory_file.cpp
)
add_library(axo::arm ALIAS axo_arm)
# The link defaults are configs/arm-link.json, compiled in (one place per fact).
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${AXO_SOURCE_DIR}/configs/arm-link.json)
file(READ ${AXO_SOURCE_DIR}/configs/arm-link.json AXO_ARM_LINK_JSON)
configure_file(src/arm/default_arm_link.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/default_arm_link.cpp @ONLY)
target_sources(axo_arm PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/default_arm_link.cpp)
target_include_directories(axo_arm PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                          $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(axo_arm PUBLIC axo::models Threads::Threads)

set_target_properties(axo_models PROPERTIES EXPORT_NAME models)
set_target_properties(axo_arm PROPERTIES EXPORT_NAME arm)
install(DIRECTORY include/axo DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
if(NOT AXO_RUNTIME_ONLY)
  # The full build installs libmodels into the package axo (top-level CMakeLists) beside libident.
  install(TARGETS axo_models axo_arm EXPORT axo_targets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  return()
endif()

# The runtime-only build installs the runtime alone: libraries, headers and the CMake package
# axo_runtime, so a controller program on the arm's board can find_package(axo_runtime) and link
# axo::models / axo::arm without the offline toolchain's dependencies.
include(CMakePackageConfigHelpers)
install(TARGETS axo_models axo_arm EXPORT axo_runtime_targets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
set(AXO_RUNTIME_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/axo_runtime)
install(EXPORT axo_runtime_targets NAMESPACE axo:: FILE axo_runtimeTargets.cmake
        DESTINATION ${AXO_RUNTIME_CMAKE_DIR})
configure_package_config_file(axo_runtimeConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/axo_runtimeConfig.cmake INSTALL_DESTINATION ${AXO_RUNTIME_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/axo_runtimeConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/axo_runtimeConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/axo_runtimeConfigVersion.cmake
        DESTINATION ${AXO_RUNTIME_CMAKE_DIR})

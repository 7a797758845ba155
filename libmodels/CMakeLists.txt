# libmodels: the physics, the parameter packs and the runtime's controllers (axo::models).
# Deployable: Eigen, nlohmann-json and libsodium only. The program that runs them on the arm (serial
# links, EMG sources, the log writer, run_arm) is libarm/ (axo::arm), one floor up.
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
  src/runtime/safety_limits.cpp
)
add_library(axo::models ALIAS axo_models)
target_include_directories(axo_models PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                             $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(axo_models PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
                                 PRIVATE PkgConfig::SODIUM)

set_target_properties(axo_models PROPERTIES EXPORT_NAME models)
install(DIRECTORY include/axo DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
# Into the package axo (the full build) or axo_runtime (the runtime-only build): top-level CMakeLists.
install(TARGETS axo_models EXPORT ${AXO_EXPORT_SET}
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})

# libmodels: the physics and the on-arm runtime. Deployable: Eigen, nlohmann-json and libsodium only.
add_library(axo_models
  src/butterworth.cpp
  src/emg_chain.cpp
  src/hill_muscle.cpp
  src/muscle_geometry.cpp
  src/muscle_torque_model.cpp
  src/nmse.cpp
  src/pack.cpp
  src/pack_parameters.cpp
  src/pack_signature.cpp
  src/runtime/arm_runtime_config.cpp
  src/runtime/computed_torque_controller.cpp
  src/runtime/muscle_runtime_config.cpp
  src/runtime/torque_estimator.cpp
  src/runtime/reference_generators.cpp
)
add_library(axo::models ALIAS axo_models)
target_include_directories(axo_models PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(axo_models PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
                                 PRIVATE PkgConfig::SODIUM)

# Thin command-line mains; the work is in libident and libmodels.
add_executable(axo-simulate axo_simulate.cpp)
target_link_libraries(axo-simulate PRIVATE axo::ident CLI11::CLI11)
add_executable(axo-inspect axo_inspect.cpp)
target_link_libraries(axo-inspect PRIVATE axo::ident CLI11::CLI11)
add_executable(axo-fit-motor axo_fit_motor.cpp)
target_link_libraries(axo-fit-motor PRIVATE axo::ident CLI11::CLI11)
add_executable(axo-validate axo_validate.cpp)
target_link_libraries(axo-validate PRIVATE axo::ident CLI11::CLI11)
add_executable(axo-fit-muscle axo_fit_muscle.cpp)
target_link_libraries(axo-fit-muscle PRIVATE axo::ident CLI11::CLI11)
add_executable(axo-pack axo_pack.cpp)
target_link_libraries(axo-pack PRIVATE axo::ident CLI11::CLI11)
# axo-arm runs on the arm: with the simulator here (--link sim), without it in the runtime-only
# build (top-level CMakeLists, AXO_RUNTIME_ONLY).
add_executable(axo-arm axo_arm.cpp)
target_link_libraries(axo-arm PRIVATE axo::arm axo::ident CLI11::CLI11)
target_compile_definitions(axo-arm PRIVATE AXO_ARM_HAVE_SIM)

# Thin command-line mains; the work is in libident and libmodels.
add_executable(axo-simulate axo_simulate.cpp)
target_link_libraries(axo-simulate PRIVATE axo::ident CLI11::CLI11)
add_executable(axo-inspect axo_inspect.cpp)
target_link_libraries(axo-inspect PRIVATE axo::ident CLI11::CLI11)
add_executable(axo-fit-motor axo_fit_motor.cpp)
target_link_libraries(axo-fit-motor PRIVATE axo::ident CLI11::CLI11)
add_executable(axo-validate axo_validate.cpp)
target_link_libraries(axo-validate PRIVATE axo::ident CLI11::CLI11)

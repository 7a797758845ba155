# Thin command-line mains; the work is in libident, libarm and libmodels, the shared command-line
# conventions in cli/ (axo::cli).
add_subdirectory(cli)
add_executable(axo-simulate axo_simulate.cpp)
target_link_libraries(axo-simulate PRIVATE axo::ident axo::cli)
add_executable(axo-inspect axo_inspect.cpp)
target_link_libraries(axo-inspect PRIVATE axo::ident axo::cli)
add_executable(axo-fit-motor axo_fit_motor.cpp)
target_link_libraries(axo-fit-motor PRIVATE axo::ident axo::cli)
add_executable(axo-validate axo_validate.cpp)
target_link_libraries(axo-validate PRIVATE axo::ident axo::cli)
add_executable(axo-fit-muscle axo_fit_muscle.cpp)
target_link_libraries(axo-fit-muscle PRIVATE axo::ident axo::cli)
if(TARGET axo_ident_mpi)  # Open MPI found: mpirun spreads the starts (libident/CMakeLists.txt)
  target_link_libraries(axo-fit-muscle PRIVATE axo_ident_mpi)
  target_compile_definitions(axo-fit-muscle PRIVATE AXO_HAVE_MPI)
  # No build-tree RUNPATH: CMake's (Open MPI's library folder and an empty entry, which the loader
  # takes for the working directory) would load a library planted where the tool runs. libmpi's
  # soname is in the loader's own path on Debian.
  set_target_properties(axo-fit-muscle PROPERTIES BUILD_WITH_INSTALL_RPATH ON)
endif()
add_executable(axo-pack axo_pack.cpp)
target_link_libraries(axo-pack PRIVATE axo::ident axo::cli)
# axo-arm runs on the arm: with the simulator here (--link sim), without it in the runtime-only
# build (top-level CMakeLists, AXO_RUNTIME_ONLY).
add_executable(axo-arm axo_arm.cpp)
target_link_libraries(axo-arm PRIVATE axo::arm axo::ident axo::cli)
target_compile_definitions(axo-arm PRIVATE AXO_ARM_HAVE_SIM)
add_executable(axo-controller-sim axo_controller_sim.cpp)
target_link_libraries(axo-controller-sim PRIVATE axo::ident axo::cli)

# Installed commands, with a man page each (help2man over --help and --version, at build time)
# and a bash completion each (the command's own `--bash-completion`, bash_completion.hpp).
set(AXO_COMMANDS axo-simulate axo-inspect axo-fit-motor axo-validate axo-fit-muscle axo-pack
                 axo-arm axo-controller-sim)
install(TARGETS ${AXO_COMMANDS} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
set(axo-simulate_NAME "simulate the AXO-arm and write logs in the lab's formats")
set(axo-inspect_NAME "summarise and screen AXO-arm log files")
set(axo-fit-motor_NAME "fit friction and motor constants of the AXO-arm's joints")
set(axo-validate_NAME "score AXO-arm parameter packs on held-out logs and write a report")
set(axo-fit-muscle_NAME "calibrate a wearer's Hill muscle parameters from Kin-Com and Myo logs")
set(axo-pack_NAME "keys, signatures and checks for AXO-arm parameter packs")
set(axo-arm_NAME "run parameter packs on the AXO-arm")
set(axo-controller-sim_NAME "run the AXO-arm controller against the simulated arm")
find_program(HELP2MAN help2man)
set(generated_docs)
foreach(cmd ${AXO_COMMANDS})
  set(completion ${CMAKE_BINARY_DIR}/completions/${cmd})
  add_custom_command(OUTPUT ${completion}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_BINARY_DIR}/completions
    COMMAND sh -c "\"$0\" --bash-completion > \"$1\"" $<TARGET_FILE:${cmd}> ${completion}
    DEPENDS ${cmd} COMMENT "bash completion for ${cmd}" VERBATIM)
  list(APPEND generated_docs ${completion})
  if(HELP2MAN)
    set(page ${CMAKE_BINARY_DIR}/man/man1/${cmd}.1)
    add_custom_command(OUTPUT ${page}
      COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_BINARY_DIR}/man/man1
      COMMAND ${HELP2MAN} --no-info --no-discard-stderr --section 1 --name ${${cmd}_NAME}
              --output ${page} $<TARGET_FILE:${cmd}>
      DEPENDS ${cmd} COMMENT "man page for ${cmd}" VERBATIM)
    list(APPEND generated_docs ${page})
    install(FILES ${page} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
  endif()
  install(FILES ${completion} DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions)
endforeach()
add_custom_target(axo_command_docs ALL DEPENDS ${generated_docs})
if(NOT HELP2MAN)
  message(STATUS "help2man not found: no man pages (scripts/setup.sh installs it)")
endif()

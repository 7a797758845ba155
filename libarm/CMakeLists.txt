# libarm (axo::arm): the program that runs the runtime on the arm. The serial port, the link
# protocols (the lab's ESCON logger board and the thesis's real-time core), the EMG sources, the
# lossless log and its writer thread, the trajectory files and their check, the signal handling
# and the supervisor, and run_arm, the control loop axo-arm runs. Linux/POSIX; beneath it only
# libmodels (axo::models), so still only Eigen, nlohmann-json and libsodium.
add_library(axo_arm
  src/arm_link_config.cpp
  src/arm_log_format.cpp
  src/arm_log_writer.cpp
  src/arm_program.cpp
  src/arm_signals.cpp
  src/arm_supervisor.cpp
  src/e3_link.cpp
  src/e3_protocol.cpp
  src/emg_source.cpp
  src/escon_link.cpp
  src/escon_protocol.cpp
  src/json_file.cpp
  src/serial_port.cpp
  src/trajectory_check.cpp
  src/trajectory_file.cpp
)
add_library(axo::arm ALIAS axo_arm)
# The link defaults are configs/arm-link.json, compiled in (one place per fact).
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${AXO_SOURCE_DIR}/configs/arm-link.json)
file(READ ${AXO_SOURCE_DIR}/configs/arm-link.json AXO_ARM_LINK_JSON)
configure_file(src/default_arm_link.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/default_arm_link.cpp @ONLY)
target_sources(axo_arm PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/default_arm_link.cpp)
target_include_directories(axo_arm PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                          $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(axo_arm PUBLIC axo::models Threads::Threads)

set_target_properties(axo_arm PROPERTIES EXPORT_NAME arm)
install(DIRECTORY include/axo DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS axo_arm EXPORT ${AXO_EXPORT_SET}
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})

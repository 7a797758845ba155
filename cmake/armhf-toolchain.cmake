# Cross-compiling the runtime for the UDOO Neo's Cortex-A9 (armhf Linux) with Debian's
# crossbuild-essential-armhf and multiarch armhf libraries (libsodium-dev:armhf, libgtest-dev:armhf);
# header-only dependencies (Eigen, nlohmann-json, CLI11) come from the build machine's /usr/include.
# Tests run under qemu-arm (Debian's qemu-user) through CMAKE_CROSSCOMPILING_EMULATOR.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR arm)
set(CMAKE_LIBRARY_ARCHITECTURE arm-linux-gnueabihf)
set(CMAKE_C_COMPILER arm-linux-gnueabihf-gcc)
set(CMAKE_CXX_COMPILER arm-linux-gnueabihf-g++)
set(CMAKE_CROSSCOMPILING_EMULATOR qemu-arm -L /usr/arm-linux-gnueabihf)
# Libraries: the armhf ones only; headers and CMake package files: the shared ones too.
set(CMAKE_FIND_ROOT_PATH /usr/arm-linux-gnueabihf /)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE BOTH)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE BOTH)
set(ENV{PKG_CONFIG_LIBDIR} "/usr/lib/arm-linux-gnueabihf/pkgconfig:/usr/share/pkgconfig")
# Executables are linked statically: one file to copy onto the board, nothing to match on its
# system; and qemu-user 7.2 (Debian 12) crashes dynamically linked armhf programs as soon as they
# start a thread (a plain pthread_create test program does it), while static ones run.
set(AXO_STATIC_EXECUTABLES ON CACHE BOOL "Link executables statically")

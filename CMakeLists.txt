cmake_minimum_required(VERSION 3.25)
project(axo-ident VERSION 0.1.0 LANGUAGES C CXX)
include(GNUInstallDirs)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(AXO_WERROR "Treat compiler warnings as errors" ON)
add_compile_options(-Wall -Wextra -Wpedantic)
if(AXO_WERROR)
  add_compile_options(-Werror)
endif()
# GCC 12 reports false -Wrestrict positives on std::string concatenation at -O2/-O3
# (GCC bugs 105329, 105651); the check is off for GCC 12 only.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  add_compile_options(-Wno-restrict)
endif()

set(AXO_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR})

# The runtime-only build: libmodels (the physics, the controllers), libarm (axo::arm), axo-arm
# without --link sim, the runtime tests, and the installed CMake package axo_runtime. It needs only
# Eigen, nlohmann-json and libsodium (plus the header-only CLI11 for axo-arm's options and
# GoogleTest for the tests): no Ceres, SUNDIALS or NLopt. This is what goes on the arm's ARM board
# (scripts/runtime_only.sh builds it natively and for armhf).
option(AXO_RUNTIME_ONLY "Build only the deployable runtime (libmodels, libarm, axo-arm, runtime tests)" OFF)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.11 REQUIRED)
# Static executables (the armhf cross build turns it on): static archives only, -static at link.
option(AXO_STATIC_EXECUTABLES "Link the executables statically" OFF)
if(AXO_STATIC_EXECUTABLES)
  set(CMAKE_FIND_LIBRARY_SUFFIXES .a)
  add_link_options(-static)
endif()
find_package(PkgConfig REQUIRED)
pkg_check_modules(SODIUM REQUIRED IMPORTED_TARGET libsodium)
find_package(Threads REQUIRED)
find_package(CLI11 2.1 REQUIRED)
# --version on every command (apps/cli/include/axo/cli/cli_conventions.hpp): the project's version, the git revision
# it was built from (regenerated at each build, cmake/git_revision.cmake) and the pack format.
set(AXO_GENERATED_DIR "${CMAKE_CURRENT_BINARY_DIR}/generated")
add_custom_target(axo_git_revision
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}
          -DOUT=${AXO_GENERATED_DIR}/axo_git_revision.h -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/git_revision.cmake
  BYPRODUCTS ${AXO_GENERATED_DIR}/axo_git_revision.h
  COMMENT "git revision for --version")
add_library(axo_version INTERFACE)
add_dependencies(axo_version axo_git_revision)
target_include_directories(axo_version INTERFACE ${AXO_GENERATED_DIR})
target_compile_definitions(axo_version INTERFACE AXO_VERSION="${PROJECT_VERSION}")
set(AXO_SHARED_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../shared" CACHE PATH
    "Folder with the shared specification, golden vectors and real logs (tests skip when absent)")
if(AXO_RUNTIME_ONLY)
  set(AXO_EXPORT_SET axo_runtime_targets)
  add_subdirectory(libmodels)
  add_subdirectory(libarm)
  add_subdirectory(apps/cli)
  add_executable(axo-arm apps/axo_arm.cpp)
  target_link_libraries(axo-arm PRIVATE axo::arm axo::cli)
  install(TARGETS axo-arm RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  # The runtime alone as the CMake package axo_runtime, so a controller program on the arm's board
  # can find_package(axo_runtime) and link axo::models / axo::arm without the offline toolchain.
  include(CMakePackageConfigHelpers)
  set(AXO_RUNTIME_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/axo_runtime)
  install(EXPORT axo_runtime_targets NAMESPACE axo:: FILE axo_runtimeTargets.cmake
          DESTINATION ${AXO_RUNTIME_CMAKE_DIR})
  configure_package_config_file(cmake/axo_runtimeConfig.cmake.in
    ${CMAKE_CURRENT_BINARY_DIR}/axo_runtimeConfig.cmake INSTALL_DESTINATION ${AXO_RUNTIME_CMAKE_DIR})
  write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/axo_runtimeConfigVersion.cmake
    VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/axo_runtimeConfig.cmake
                ${CMAKE_CURRENT_BINARY_DIR}/axo_runtimeConfigVersion.cmake
          DESTINATION ${AXO_RUNTIME_CMAKE_DIR})
  include(CTest)
  if(BUILD_TESTING)
    find_package(GTest REQUIRED)
    include(GoogleTest)
    add_subdirectory(tests/models)
    add_subdirectory(tests/runtime)
    add_subdirectory(tests/arm)
  endif()
  return()
endif()

# The offline toolchain's dependencies: all from Debian 12 packages (scripts/setup.sh).
find_package(Ceres 2.1 REQUIRED)
# Debian ships the C and the C++ flavours of NLopt under the same package name; ask for the C++ one.
find_package(NLopt 2.7 REQUIRED CONFIG HINTS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/nlopt_cxx)
if(NOT TARGET NLopt::nlopt_cxx)
  message(FATAL_ERROR "NLopt's C++ API (libnlopt-cxx-dev) not found; run scripts/setup.sh")
endif()
find_package(SUNDIALS 6.4 REQUIRED)
# oneTBB (libtbb-dev): the persistent worker pool of the batch evaluations (run/worker_pool.hpp).
find_package(TBB REQUIRED)
find_path(FCCP_INCLUDE_DIR libfccp/csv.h REQUIRED)
find_path(VALIJSON_INCLUDE_DIR valijson/validator.hpp REQUIRED)


# The fuzz build (scripts/fuzz.sh, clang): only the fuzz targets.
option(AXO_FUZZ "Build the libFuzzer targets instead of the project (needs clang)" OFF)
if(AXO_FUZZ)
  add_subdirectory(fuzz)
  return()
endif()

# The libraries are static; position-independent so the Python module (python/) can link them.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(AXO_EXPORT_SET axo_targets)
add_subdirectory(libmodels)
add_subdirectory(libarm)
add_subdirectory(libident)
add_subdirectory(apps)
add_subdirectory(bench)
add_subdirectory(docs)
add_subdirectory(python)

# What the main job (scripts/run.sh) needs and nothing else: the commands it runs, the Python
# module and the documentation site (the report links into it). `cmake --build build --target
# main-job`; scripts/test.sh builds everything.
add_custom_target(main-job)
add_dependencies(main-job axo-inspect axo-fit-motor axo-fit-muscle axo-validate axo-simulate)
foreach(t _axo docs)
  if(TARGET ${t})
    add_dependencies(main-job ${t})
  endif()
endforeach()

# The installed package: `cmake --install build --prefix P` puts the libraries, headers,
# commands, man pages and bash completions under P, with the CMake package axo
# (find_package(axo) -> axo::models, axo::arm, axo::ident) and the pkg-config file axo.pc.
include(CMakePackageConfigHelpers)
set(AXO_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/axo)
install(EXPORT axo_targets NAMESPACE axo:: FILE axoTargets.cmake DESTINATION ${AXO_CMAKE_DIR})
configure_package_config_file(cmake/axoConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/axoConfig.cmake
  INSTALL_DESTINATION ${AXO_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/axoConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/axoConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/axoConfigVersion.cmake
        DESTINATION ${AXO_CMAKE_DIR})
file(RELATIVE_PATH AXO_PC_TO_PREFIX /p/${CMAKE_INSTALL_LIBDIR}/pkgconfig /p)
configure_file(cmake/axo.pc.in ${CMAKE_CURRENT_BINARY_DIR}/axo.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/axo.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

include(CTest)
if(BUILD_TESTING)
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()

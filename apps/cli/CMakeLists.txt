# axo::cli: what every command shares on its command line (the exit codes and their --help text,
# usage errors -> 2, --version, --json, the bash completion from CLI11's own options). Header-only;
# the apps and axo-bench link it, and nothing else of ours depends on it.
add_library(axo_cli INTERFACE)
add_library(axo::cli ALIAS axo_cli)
target_include_directories(axo_cli INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(axo_cli INTERFACE axo::models CLI11::CLI11 axo_version)

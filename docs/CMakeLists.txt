# The documentation site: the pages of docs/ by MkDocs, the C++ API of libmodels and
# libident by Doxygen, both from Debian (mkdocs, doxygen), into build/site/ (open index.html; no
# network needed). `cmake --build build --target docs`; the test suite builds and checks it.
find_program(AXO_MKDOCS mkdocs)
find_program(AXO_DOXYGEN doxygen)
if(AXO_MKDOCS AND AXO_DOXYGEN)
  set(AXO_SITE_DIR ${CMAKE_BINARY_DIR}/site)
  set(AXO_SITE_DIR ${AXO_SITE_DIR} PARENT_SCOPE)
  set(AXO_DOXYGEN_DIR ${CMAKE_BINARY_DIR}/doxygen)
  configure_file(mkdocs.yml.in ${CMAKE_BINARY_DIR}/docs/mkdocs.yml @ONLY)
  configure_file(Doxyfile.in ${CMAKE_BINARY_DIR}/docs/Doxyfile @ONLY)
  add_custom_target(docs
    COMMAND ${AXO_DOXYGEN} ${CMAKE_BINARY_DIR}/docs/Doxyfile
    COMMAND ${AXO_MKDOCS} build --strict --quiet -f ${CMAKE_BINARY_DIR}/docs/mkdocs.yml
    COMMAND ${CMAKE_COMMAND} -E copy_directory ${AXO_DOXYGEN_DIR}/html ${AXO_SITE_DIR}/api
    COMMAND ${CMAKE_COMMAND} -E echo "docs: ${AXO_SITE_DIR}/index.html"
    VERBATIM)
else()
  message(STATUS "mkdocs or doxygen not found: no docs target (scripts/setup.sh installs both)")
endif()

# The documentation site: the pages of docs/ by MkDocs, the C++ API of libmodels, libarm and
# libident by Doxygen (into the site's api/ by docs/theme/hooks.py), both from Debian (mkdocs,
# doxygen), into build/site/ (open index.html from disk; search works there too; no network
# needed). `cmake --build build --target docs`; the test suite builds and checks it.
find_program(AXO_MKDOCS mkdocs)
find_program(AXO_DOXYGEN doxygen)
if(AXO_MKDOCS AND AXO_DOXYGEN)
  set(AXO_SITE_DIR ${CMAKE_BINARY_DIR}/site)
  set(AXO_SITE_DIR ${AXO_SITE_DIR} PARENT_SCOPE)
  set(AXO_DOXYGEN_DIR ${CMAKE_BINARY_DIR}/doxygen)
  configure_file(mkdocs.yml.in ${CMAKE_BINARY_DIR}/docs/mkdocs.yml @ONLY)
  configure_file(doxygen/Doxyfile.in ${CMAKE_BINARY_DIR}/docs/Doxyfile @ONLY)
  # Doxygen's own default layout with one tab more on every API page: back to the site.
  set(AXO_DOXYGEN_LAYOUT ${CMAKE_BINARY_DIR}/docs/DoxygenLayout.xml)
  execute_process(COMMAND ${AXO_DOXYGEN} -l ${AXO_DOXYGEN_LAYOUT}.default
                  OUTPUT_QUIET ERROR_QUIET RESULT_VARIABLE layout_result)
  if(NOT layout_result EQUAL 0)
    message(FATAL_ERROR "doxygen -l failed (${layout_result})")
  endif()
  file(READ ${AXO_DOXYGEN_LAYOUT}.default layout)
  string(REPLACE "<navindex>"
         "<navindex>\n    <tab type=\"user\" url=\"../index.html\" title=\"axo-ident docs\"/>"
         layout "${layout}")
  file(WRITE ${AXO_DOXYGEN_LAYOUT} "${layout}")
  add_custom_target(docs
    COMMAND ${AXO_DOXYGEN} ${CMAKE_BINARY_DIR}/docs/Doxyfile
    COMMAND ${AXO_MKDOCS} build --strict --quiet -f ${CMAKE_BINARY_DIR}/docs/mkdocs.yml
    COMMAND ${CMAKE_COMMAND} -E echo "docs: ${AXO_SITE_DIR}/index.html"
    VERBATIM)
  # Installed beside the commands when it was built (axo-validate's report links into it).
  install(DIRECTORY ${AXO_SITE_DIR}/ DESTINATION ${CMAKE_INSTALL_DOCDIR}/html OPTIONAL)
else()
  message(STATUS "mkdocs or doxygen not found: no docs target (scripts/setup.sh installs both)")
endif()

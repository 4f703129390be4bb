# The `view` subcommand's page (apps/continuum-plan/viewer_page.cpp) inlines three.js from
# Debian's libjs-three (scripts/install-deps.sh; OrbitControls and the fat lines of its examples) and the page's own HTML, CSS and JavaScript
# (apps/continuum-plan/viewer/). All are compiled into continuum-plan as byte arrays, so the
# binary writes self-contained pages wherever it runs; nothing is read from disk at run time.
find_path(CONTINUUM_THREE_JS_DIR three.min.js
  PATHS /usr/share/javascript/three
  DOC "Folder of three.min.js (Debian: libjs-three)")
if(NOT CONTINUUM_THREE_JS_DIR OR NOT EXISTS ${CONTINUUM_THREE_JS_DIR}/examples/js/controls/OrbitControls.js
   OR NOT EXISTS ${CONTINUUM_THREE_JS_DIR}/examples/js/lines/Line2.js)
  message(FATAL_ERROR "three.js not found: install Debian's libjs-three (scripts/install-deps.sh) "
    "or set CONTINUUM_THREE_JS_DIR to the folder of three.min.js and its examples/js/ (controls/OrbitControls.js, lines/)")
endif()
set(viewer_dir ${PROJECT_SOURCE_DIR}/apps/continuum-plan/viewer)
set(viewer_inputs
  three_js=${CONTINUUM_THREE_JS_DIR}/three.min.js
  orbit_controls_js=${CONTINUUM_THREE_JS_DIR}/examples/js/controls/OrbitControls.js
  line_segments_geometry_js=${CONTINUUM_THREE_JS_DIR}/examples/js/lines/LineSegmentsGeometry.js
  line_geometry_js=${CONTINUUM_THREE_JS_DIR}/examples/js/lines/LineGeometry.js
  line_material_js=${CONTINUUM_THREE_JS_DIR}/examples/js/lines/LineMaterial.js
  line_segments2_js=${CONTINUUM_THREE_JS_DIR}/examples/js/lines/LineSegments2.js
  line2_js=${CONTINUUM_THREE_JS_DIR}/examples/js/lines/Line2.js
  page_html=${viewer_dir}/page.html
  page_css=${viewer_dir}/viewer.css
  page_js=${viewer_dir}/viewer.js)
set(viewer_files "")
foreach(entry IN LISTS viewer_inputs)
  string(REGEX REPLACE "^[^=]*=" "" path "${entry}")
  list(APPEND viewer_files ${path})
endforeach()
set(viewer_source ${PROJECT_BINARY_DIR}/generated/viewer_assets.cpp)
string(REPLACE ";" "|" viewer_list "${viewer_inputs}")
add_custom_command(OUTPUT ${viewer_source}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${viewer_source} -DNAMESPACE=cli::viewer_assets
          "-DFILES=${viewer_list}" -P ${PROJECT_SOURCE_DIR}/cmake/EmbedFiles.cmake
  DEPENDS ${viewer_files} ${PROJECT_SOURCE_DIR}/cmake/EmbedFiles.cmake
  COMMENT "Embedding three.js and the viewer page"
  VERBATIM)
target_sources(continuum-plan PRIVATE ${viewer_source})

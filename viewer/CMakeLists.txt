# The page's files are compiled into the viewer (viewer_assets.h), so the
# binary serves everything the page needs and nothing comes from elsewhere.
set(VIEWER_WEB index.html viewer.js viewer.css)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
  web/index.html web/viewer.js web/viewer.css)
file(READ web/index.html VIEWER_INDEX_HTML)
file(READ web/viewer.js VIEWER_JS)
file(READ web/viewer.css VIEWER_CSS)
configure_file(viewer_assets.h.in ${CMAKE_CURRENT_BINARY_DIR}/include/viewer/viewer_assets.h @ONLY)
add_executable(viewer main.cc http_server.cc)
target_include_directories(viewer PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/include)
target_link_libraries(viewer PRIVATE common)

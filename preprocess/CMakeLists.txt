# citylod::preprocess: city model input, analysis, clustering, generalization, tileset writing.
# Sources are globbed per room (src/<room>/*.cpp) so work in different rooms never edits this file.
# CGAL, TBB and meshoptimizer stay PRIVATE; only src/cgal/ includes CGAL headers.
file(GLOB CITYLOD_PREPROCESS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*/*.cpp)
add_library(citylod_preprocess ${CITYLOD_PREPROCESS_SOURCES})
add_library(citylod::preprocess ALIAS citylod_preprocess)
citylod_target(citylod_preprocess)
target_include_directories(citylod_preprocess
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(citylod_preprocess
  PUBLIC citylod::core
  PRIVATE nlohmann_json::nlohmann_json simdjson::simdjson pugixml::pugixml PROJ::proj TBB::tbb
          meshoptimizer::meshoptimizer JPEG::JPEG CGAL::CGAL PkgConfig::STB PkgConfig::CLIPPER Threads::Threads)

# citylod::preprocess: city model input, analysis, clustering, generalization, tileset writing.
# It holds no code yet (the city model input issue brings the first readers); the target exists so that
# tools and tests link against the final layout from the start.
add_library(citylod_preprocess INTERFACE)
add_library(citylod::preprocess ALIAS citylod_preprocess)
target_include_directories(citylod_preprocess INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(citylod_preprocess INTERFACE citylod::core)

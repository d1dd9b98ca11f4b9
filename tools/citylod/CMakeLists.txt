add_executable(citylod
  main.cpp
  SceneSource.cpp
  OpenPlatform.cpp
  cmd_render.cpp
  cmd_path.cpp
  TilesetOptions.cpp
  ViewTileset.cpp
  cmd_view.cpp
  cmd_inspect.cpp
  cmd_generate.cpp
  cmd_cluster.cpp
  cmd_build.cpp
)
citylod_target(citylod)
target_link_libraries(citylod PRIVATE citylod::engine citylod::preprocess CLI11::CLI11 PkgConfig::EPOXY PkgConfig::IMGUI glfw
                                      nlohmann_json::nlohmann_json)

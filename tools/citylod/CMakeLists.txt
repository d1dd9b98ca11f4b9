add_executable(citylod
  main.cpp
  SceneSource.cpp
  cmd_render.cpp
  cmd_view.cpp
  cmd_inspect.cpp
)
citylod_target(citylod)
target_link_libraries(citylod PRIVATE citylod::engine citylod::preprocess CLI11::CLI11 PkgConfig::EPOXY glfw
                                      nlohmann_json::nlohmann_json)

# citylod::core: value types, file and image I/O, glTF scene reading. No GL.
add_library(citylod_core
  src/core/Result.cpp
  src/core/FileIo.cpp
  src/core/Image.cpp
  src/core/Scene.cpp
  src/core/Semantics.cpp
  src/core/TestScenes.cpp
  src/core/GltfSceneReader.cpp
  src/core/TilesetRead.cpp
  src/core/TilesetWrite.cpp
  src/core/TilesetVolume.cpp
  src/core/TilesetS2.cpp
  src/core/TilesetFrame.cpp
  src/core/Geodesy.cpp
  src/core/TileContent.cpp
  src/core/GltfMeshopt.cpp
  src/core/GltfDraco.cpp
)
add_library(citylod::core ALIAS citylod_core)
citylod_target(citylod_core)
target_include_directories(citylod_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(citylod_core
  PUBLIC glm::glm spdlog::spdlog
  PRIVATE TinyGLTF::TinyGLTF PkgConfig::STB nlohmann_json::nlohmann_json meshoptimizer::meshoptimizer)
target_compile_definitions(citylod_core PUBLIC GLM_FORCE_XYZW_ONLY)
# Draco (KHR_draco_mesh_compression): GltfDraco.cpp decodes it with libdraco when CITYLOD_DRACO is ON.
# Off by default: Debian's libdraco (1.5.5) bundles its own tinygltf (117 exported symbols, another
# version and Model layout) that collides with libtinygltf at link time (a crash in ~Model was seen), so
# Draco files are refused with "requires extension KHR_draco_mesh_compression" until that is isolated.
option(CITYLOD_DRACO "Decode KHR_draco_mesh_compression with libdraco (see the note above)" OFF)
if(CITYLOD_DRACO)
  find_package(draco REQUIRED)
  target_link_libraries(citylod_core PRIVATE draco::draco_static)
  target_compile_definitions(citylod_core PRIVATE CITYLOD_HAVE_DRACO)
endif()

# citylod::engine: platforms (EGL headless, GLFW), the GL layer, the renderer.
add_library(citylod_engine
  src/gl/Buffer.cpp
  src/gl/VertexArray.cpp
  src/gl/Texture.cpp
  src/gl/Framebuffer.cpp
  src/gl/Program.cpp
  src/gl/TimerQuery.cpp
  src/gl/Debug.cpp
  src/platform/GlContextInfo.cpp
  src/platform/EglHeadlessPlatform.cpp
  src/platform/GlfwWindowPlatform.cpp
  src/render/Camera.cpp
  src/render/Renderer.cpp
  src/render/Section.cpp
  src/render/SectionCaps.cpp
  src/render/Stats.cpp
  src/lod/ViewState.cpp
  src/lod/LodTree.cpp
  src/lod/LodSelector.cpp
  src/render/CameraPath.cpp
  src/render/TileRenderer.cpp
  src/stream/TileStreamer.cpp
  src/stream/TileDecoder.cpp
  src/stream/TilesetView.cpp
  src/stream/FlyThrough.cpp
)
add_library(citylod::engine ALIAS citylod_engine)
citylod_target(citylod_engine)
target_include_directories(citylod_engine
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(citylod_engine
  PUBLIC citylod::core
  PRIVATE PkgConfig::EPOXY PkgConfig::EGL glfw Threads::Threads nlohmann_json::nlohmann_json)

file(GLOB CITYLOD_SHADERS CONFIGURE_DEPENDS
  ${CMAKE_SOURCE_DIR}/shaders/*.vert ${CMAKE_SOURCE_DIR}/shaders/*.frag ${CMAKE_SOURCE_DIR}/shaders/*.geom
  ${CMAKE_SOURCE_DIR}/shaders/*.comp)
citylod_embed_shaders(citylod_engine ${CITYLOD_SHADERS})

# citylod::bench: GL-free parts of the benchmark harness (citylod bench): image metrics (SSIM), power-law
# fits, report writing and gnuplot plots. The measuring loop lives in tools/citylod/bench.
add_library(citylod_bench
  src/bench/ImageMetrics.cpp
  src/bench/Scaling.cpp
  src/bench/BenchReport.cpp
  src/bench/BenchPlots.cpp
)
add_library(citylod::bench ALIAS citylod_bench)
citylod_target(citylod_bench)
target_link_libraries(citylod_bench PUBLIC citylod::engine PRIVATE nlohmann_json::nlohmann_json)

# citylod::core: value types, file and image I/O, glTF scene reading. No GL.
add_library(citylod_core
  src/core/Result.cpp
  src/core/FileIo.cpp
  src/core/Image.cpp
  src/core/JpegDecode.cpp
  src/core/Scene.cpp
  src/core/Semantics.cpp
  src/core/TestScenes.cpp
  src/core/GltfSceneReader.cpp
  src/core/TilesetRead.cpp
  src/core/TilesetWrite.cpp
  src/core/TilesetVolume.cpp
  src/core/TilesetS2.cpp
  src/core/TilesetImplicit.cpp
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
  PRIVATE TinyGLTF::TinyGLTF PkgConfig::STB nlohmann_json::nlohmann_json meshoptimizer::meshoptimizer JPEG::JPEG)
target_compile_definitions(citylod_core PUBLIC GLM_FORCE_XYZW_ONLY)
# Draco (KHR_draco_mesh_compression): GltfDraco.cpp decodes it through citylod_draco, a shared library of
# its own (src/core/DracoCodec.h says why): Debian's libdraco (1.5.5) bundles its own tinygltf (another
# version and Model layout, >100 exported symbols) that collided with libtinygltf when libdraco.a was
# linked into citylod_core (a crash in ~Model). citylod_draco links libdraco.a with every symbol local
# (--exclude-libs,ALL, hidden visibility, a version script exporting citylod::dracocodec::* only); its
# interface passes raw buffers, no tinygltf types. The ctest DracoCodecExportsOnlyItsInterface checks it.
# OFF: Draco files are refused with "requires extension KHR_draco_mesh_compression".
option(CITYLOD_USE_DRACO "Decode KHR_draco_mesh_compression with Debian's libdraco (libdraco-dev)" ON)
if(CITYLOD_USE_DRACO)
  find_package(draco REQUIRED)
  add_library(citylod_draco SHARED src/core/DracoCodec.cpp)
  citylod_target(citylod_draco)
  set_target_properties(citylod_draco PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
                                                 LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/core/DracoCodec.map)
  target_link_libraries(citylod_draco PRIVATE draco::draco_static)
  target_link_options(citylod_draco PRIVATE -Wl,--exclude-libs,ALL -Wl,-z,defs
                      -Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/src/core/DracoCodec.map)
  target_link_libraries(citylod_core PRIVATE citylod_draco)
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
  src/render/PreparedModel.cpp
  src/render/TextureLevels.cpp
  src/render/Section.cpp
  src/render/SectionCaps.cpp
  src/render/SectionPick.cpp
  src/render/SectionGizmo.cpp
  src/render/Stats.cpp
  src/lod/ViewState.cpp
  src/lod/LodTree.cpp
  src/lod/LodSelector.cpp
  src/lod/OcclusionBuffer.cpp
  src/lod/OccludeeTree.cpp
  src/lod/FacingClasses.cpp
  src/lod/CrossFade.cpp
  src/lod/FrameBudget.cpp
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

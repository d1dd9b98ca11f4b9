find_package(GTest REQUIRED)
include(GoogleTest)

# Helpers shared by all suites: image comparison with golden files, process runner, data paths.
add_library(citylod_test_support STATIC support/ImageCompare.cpp support/RunProcess.cpp support/TestTileset.cpp)
citylod_target(citylod_test_support)
target_include_directories(citylod_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(citylod_test_support PUBLIC citylod::core GTest::gtest)
target_compile_definitions(citylod_test_support PRIVATE
  CITYLOD_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/golden"
  CITYLOD_TEST_OUTPUT_DIR="${CMAKE_BINARY_DIR}/test-output"
  CITYLOD_SHARED_DATA="${CITYLOD_SHARED_DATA}"
  CITYLOD_EXE="$<$<TARGET_EXISTS:citylod>:$<TARGET_FILE:citylod>>")

# citylod_test_suite(<name> LABEL <label> SOURCES ... [LIBS ...])
function(citylod_test_suite name)
  cmake_parse_arguments(T "" "LABEL" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  citylod_target(${name})
  target_link_libraries(${name} PRIVATE citylod_test_support GTest::gtest_main ${T_LIBS})
  # GoogleTest's EXPECT_/ASSERT_ macros are built to be safe inside an unbraced if (they guard against a
  # dangling else themselves), so GCC's -Wdangling-else only reports false positives in tests.
  target_compile_options(${name} PRIVATE $<$<CXX_COMPILER_ID:GNU>:-Wno-dangling-else>)
  gtest_discover_tests(${name} PROPERTIES LABELS ${T_LABEL} DISCOVERY_TIMEOUT 60)
endfunction()

citylod_test_suite(citylod_unit_tests LABEL unit
  SOURCES unit/test_stats.cpp unit/test_camera.cpp unit/test_image.cpp unit/test_file_io.cpp
          unit/test_image_compare.cpp unit/test_gltf_reader.cpp unit/test_shader_log.cpp
          unit/test_tileset_conformance.cpp unit/test_tileset.cpp unit/test_lod_selector.cpp unit/test_occlusion.cpp
          unit/test_camera_path.cpp unit/test_stream.cpp unit/test_section.cpp unit/test_section_pick.cpp unit/test_section_gizmo.cpp unit/test_geodesy.cpp
          unit/test_bench.cpp unit/test_gltf_draco.cpp unit/test_tileset_implicit.cpp unit/test_texture_levels.cpp unit/test_facing_classes.cpp unit/test_cross_fade.cpp unit/test_frame_budget.cpp
  LIBS citylod::engine citylod::bench nlohmann_json::nlohmann_json)
target_include_directories(citylod_unit_tests PRIVATE ${CMAKE_SOURCE_DIR}/engine/src)
if(CITYLOD_USE_DRACO)  # engine/CMakeLists.txt: core decodes Draco through citylod_draco, else refuses it by name
  target_compile_definitions(citylod_unit_tests PRIVATE CITYLOD_HAVE_DRACO)
  target_link_libraries(citylod_unit_tests PRIVATE citylod_draco)  # test_gltf_draco.cpp encodes with it
  add_test(NAME DracoCodecExportsOnlyItsInterface
           COMMAND ${CMAKE_COMMAND} -DLIB=$<TARGET_FILE:citylod_draco> -DNM=${CMAKE_NM}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/support/CheckDracoExports.cmake)
  set_tests_properties(DracoCodecExportsOnlyItsInterface PROPERTIES LABELS unit)
endif()

# Preprocess unit tests: one file per room under tests/unit/preprocess/ (globbed, so rooms never collide).
file(GLOB CITYLOD_PREPROCESS_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/preprocess/*.cpp)
citylod_test_suite(citylod_preprocess_tests LABEL unit
  SOURCES ${CITYLOD_PREPROCESS_TESTS}
  LIBS citylod::preprocess)
target_include_directories(citylod_preprocess_tests PRIVATE ${CMAKE_SOURCE_DIR}/preprocess/src ${CMAKE_SOURCE_DIR}/engine/src)  # test_jpeg_decode: core/JpegDecode.h

citylod_test_suite(citylod_gl_tests LABEL gl
  SOURCES gl/test_platform.cpp gl/test_gl_objects.cpp gl/test_golden.cpp gl/test_tileset_render.cpp ${CITYLOD_EXTRA_GL_TESTS}
  LIBS citylod::engine PkgConfig::EPOXY)
target_include_directories(citylod_gl_tests PRIVATE ${CMAKE_SOURCE_DIR}/engine/src)

# Cross-sections (room sections): GPU caps and CPU profiles, compared in one view.
citylod_test_suite(citylod_section_tests LABEL gl
  SOURCES section/test_section_caps.cpp section/test_section_iou.cpp
  LIBS citylod::engine citylod::preprocess PkgConfig::EPOXY)
target_include_directories(citylod_section_tests PRIVATE ${CMAKE_SOURCE_DIR}/engine/src ${CMAKE_CURRENT_SOURCE_DIR}/gl
                                                         ${CMAKE_CURRENT_SOURCE_DIR}/section)

if(TARGET citylod)
  citylod_test_suite(citylod_e2e_tests LABEL e2e SOURCES e2e/test_cli.cpp e2e/test_cli_inspect_city.cpp e2e/test_cli_generate.cpp e2e/test_cli_tileset.cpp
          e2e/test_cli_cluster.cpp e2e/test_cli_build.cpp e2e/test_cli_section.cpp e2e/test_cli_bench.cpp
          e2e/test_cli_generalize.cpp e2e/test_cli_semantic.cpp)
  add_dependencies(citylod_e2e_tests citylod)
  target_link_libraries(citylod_e2e_tests PRIVATE nlohmann_json::nlohmann_json)  # test_cli_bench reads report.json

  # Interoperability (issue #10): georeferenced builds, foreign 3D Tiles in our runtime. Links preprocess for
  # PROJ, so the tests can compute what the CLI should have written.
  citylod_test_suite(citylod_interop_tests LABEL e2e SOURCES e2e/test_cli_interop.cpp
          LIBS citylod::preprocess meshoptimizer::meshoptimizer)
  add_dependencies(citylod_interop_tests citylod)
  # CesiumJS in headless Chromium (label browser: a minute of software WebGL; not rerun in the sanitizer pass).
  citylod_test_suite(citylod_cesium_tests LABEL browser SOURCES e2e/test_cesium.cpp LIBS citylod::preprocess)
  target_compile_definitions(citylod_cesium_tests PRIVATE CITYLOD_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  add_dependencies(citylod_cesium_tests citylod)
endif()

# Google Benchmark programs: tests/bench/*.cpp, one executable (not run by ctest; speed is measured, not
# asserted): build/tests/citylod_benchmarks --benchmark_filter=...
file(GLOB CITYLOD_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cpp)
if(CITYLOD_BENCH_SOURCES)
  find_package(benchmark REQUIRED)
  add_executable(citylod_benchmarks ${CITYLOD_BENCH_SOURCES})
  citylod_target(citylod_benchmarks)
  target_link_libraries(citylod_benchmarks PRIVATE citylod::engine citylod::preprocess citylod_test_support
                                                   PkgConfig::STB benchmark::benchmark_main)  # bench_jpeg_decode compares stb_image
  target_include_directories(citylod_benchmarks PRIVATE ${CMAKE_SOURCE_DIR}/engine/src ${CMAKE_SOURCE_DIR}/preprocess/src)
endif()

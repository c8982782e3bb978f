# One test binary per library, each test registered with CTest.
include(GoogleTest)

function(finray_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(${name} PRIVATE FINRAY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

finray_test(core_tests SOURCES core/mesh_test.cpp core/atomic_file_test.cpp LIBS finray_core)
finray_test(deform_tests
  SOURCES deform/bspline_test.cpp deform/control_axis_test.cpp deform/bind_test.cpp deform/distance_test.cpp
          deform/body_wave_test.cpp
  LIBS finray_deform finray_fish)
finray_test(renderer_tests
  SOURCES renderer/analytic_test.cpp renderer/bsdf_test.cpp renderer/image_io_test.cpp renderer/sampler_test.cpp
  LIBS finray_render TBB::tbb)
finray_test(fish_tests SOURCES fish/tuna_test.cpp fish/gltf_model_test.cpp LIBS finray_fish)
finray_test(app_tests
  SOURCES app/scene_file_test.cpp app/frame_list_test.cpp app/fish_rig_test.cpp app/render_smoke_test.cpp
          app/cli_test.cpp
  LIBS finray_app)
target_compile_definitions(app_tests PRIVATE FINRAY_EXE="$<TARGET_FILE:finray>")
add_dependencies(app_tests finray)

# The scene parser under fuzzing: a short deterministic pass with any compiler,
# and libFuzzer with sanitizers where clang is installed (skipped otherwise).
add_executable(scene_fuzz_replay fuzz/scene_fuzz.cpp fuzz/replay_main.cpp)
target_link_libraries(scene_fuzz_replay PRIVATE finray_app)
add_test(NAME fuzz.scene_replay
         COMMAND scene_fuzz_replay 200000 ${PROJECT_SOURCE_DIR}/scenes ${PROJECT_SOURCE_DIR}/tests/fuzz/corpus)
add_test(NAME fuzz.scene_libfuzzer
         COMMAND ${PROJECT_SOURCE_DIR}/tests/fuzz/run_libfuzzer ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/fuzz 20)
set_tests_properties(fuzz.scene_libfuzzer PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)

# The application: scene file -> fish rig -> per-frame deform -> render -> write,
# in rooms by concern, each using only itself and the rooms listed before it
# (tools/check_layers):
#   scene/     the scene file and the files it names (tracks, photographs), read
#   shot/      a shot assembled from it: the fish rigged, the school, the camera's path, props and helpers
#   export/    what a shot is, written: meshes, tracks, the report page
#   jobs/      jobs: which frames, claims and shards, rendering them, labels, figures, video
#   commands/  the commands (main.cpp is the CLI)
add_library(finray_app scene/json_reader.cpp scene/csv_table.cpp scene/scene_file.cpp scene/render_sections.cpp
            scene/fish_section.cpp scene/school_section.cpp scene/figure_section.cpp scene/variations.cpp
            scene/track_file.cpp scene/track_layouts.cpp scene/photo_source.cpp shot/scene_fish.cpp shot/scene_school.cpp shot/camera_path.cpp
            shot/props.cpp shot/helpers.cpp export/mesh_export.cpp export/track_export.cpp jobs/frame_list.cpp
            jobs/frame_claim.cpp jobs/shard.cpp jobs/render_job.cpp jobs/labels.cpp jobs/video.cpp jobs/figures.cpp
            commands/cmd_render.cpp commands/cmd_info.cpp commands/cmd_stats.cpp commands/cmd_bench.cpp
            commands/cmd_export.cpp commands/cmd_figures.cpp commands/cmd_report.cpp commands/cmd_photo.cpp)
target_link_libraries(finray_app PUBLIC finray_swim finray_render nlohmann_json::nlohmann_json
                      PRIVATE TBB::tbb)
target_compile_definitions(finray_app PUBLIC FINRAY_VERSION="${PROJECT_VERSION}")
# The report's page, built into the binary; three.js, where scripts/install-deps puts it.
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/export/report.html FINRAY_REPORT_HTML)
configure_file(export/report_page.h.in ${CMAKE_CURRENT_BINARY_DIR}/report_page.h @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS export/report.html)
target_include_directories(finray_app PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
set_source_files_properties(commands/cmd_report.cpp PROPERTIES
                            COMPILE_DEFINITIONS FINRAY_THREE_DIR="${PROJECT_SOURCE_DIR}/tools/node_modules/three")

add_executable(finray commands/main.cpp)
target_link_libraries(finray PRIVATE finray_app CLI11::CLI11 TBB::tbb)

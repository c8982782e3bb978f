# The application: scene file -> fish rig -> per-frame deform -> render -> write.
add_library(finray_app json_reader.cpp csv_table.cpp track_file.cpp track_export.cpp scene_file.cpp fish_section.cpp school_section.cpp scene_school.cpp render_sections.cpp figure_section.cpp scene_fish.cpp photo_source.cpp helpers.cpp figures.cpp render_job.cpp labels.cpp variations.cpp camera_path.cpp frame_list.cpp shard.cpp video.cpp
            mesh_export.cpp props.cpp frame_claim.cpp cmd_render.cpp cmd_info.cpp cmd_stats.cpp cmd_bench.cpp cmd_export.cpp cmd_figures.cpp cmd_report.cpp cmd_photo.cpp)
target_link_libraries(finray_app PUBLIC finray_swim finray_render nlohmann_json::nlohmann_json
                      PRIVATE TBB::tbb)
target_compile_definitions(finray_app PUBLIC FINRAY_VERSION="${PROJECT_VERSION}")
# The report's page, built into the binary; three.js, where scripts/install-deps puts it.
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/report.html FINRAY_REPORT_HTML)
configure_file(report_page.h.in ${CMAKE_CURRENT_BINARY_DIR}/report_page.h @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS report.html)
target_include_directories(finray_app PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
set_source_files_properties(cmd_report.cpp PROPERTIES
                            COMPILE_DEFINITIONS FINRAY_THREE_DIR="${PROJECT_SOURCE_DIR}/tools/node_modules/three")

add_executable(finray main.cpp)
target_link_libraries(finray PRIVATE finray_app CLI11::CLI11 TBB::tbb)

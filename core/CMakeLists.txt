add_library(finray_core mesh.cpp atomic_file.cpp texture.cpp shapes.cpp json_nesting.cpp smoothing.cpp)
target_include_directories(finray_core PUBLIC ${PROJECT_SOURCE_DIR})

# Fish models: the procedural species.
add_library(finray_fish tuna.cpp)
target_link_libraries(finray_fish PUBLIC finray_core)

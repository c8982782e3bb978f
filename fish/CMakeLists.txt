# Fish models: the procedural species, and fish from model files (glTF by tinygltf, the rest by Assimp).
add_library(finray_fish procedural.cpp species.cpp tuna.cpp squirrelfish.cpp eel.cpp horse_mackerel.cpp boxfish.cpp
            filefish.cpp porcupinefish.cpp flounder.cpp dolphin.cpp fin_box.cpp skin.cpp gltf_model.cpp gltf_materials.cpp gltf_writer.cpp assimp_model.cpp levels_of_detail.cpp fins.cpp
            photo_cutout.cpp photo_silhouette.cpp photo_broad_fins.cpp photo_fish.cpp photo_body.cpp photo_fins.cpp photo_eye.cpp photo_fin_base.cpp)
target_link_libraries(finray_fish PUBLIC finray_core PRIVATE TinyGLTF::TinyGLTF assimp::assimp opencv_imgproc_only)

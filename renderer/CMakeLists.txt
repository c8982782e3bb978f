# The path tracer: meshes, materials, lights and a camera in; images out.
add_library(finray_render quads.cpp renderer.cpp ground_truth.cpp sample_pool.cpp pixel_filter.cpp emitters.cpp lights.cpp integrator.cpp surface_point.cpp denoise.cpp denoise_nlm.cpp denoise_regression.cpp bsdf.cpp environment.cpp caustics.cpp ray_scene.cpp image_io.cpp)
target_link_libraries(finray_render PUBLIC finray_core PRIVATE embree TBB::tbb PkgConfig::OpenImageIO)

# The control-axis FFD library: positions and an axis in, positions out.
add_library(finray_deform bspline.cpp control_axis.cpp closest_point.cpp sampled_axis.cpp bind.cpp distance.cpp body_wave.cpp)
target_link_libraries(finray_deform PUBLIC finray_core PRIVATE TBB::tbb)

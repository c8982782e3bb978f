# The animation: a fish model rigged to control axes, swum over a shot, posed per frame.
add_library(finray_swim gait.cpp path.cpp fin_rig.cpp rig.cpp pose.cpp measure.cpp school.cpp school_bodies.cpp school_stats.cpp school_swim.cpp track.cpp tracked_fish.cpp)
target_link_libraries(finray_swim PUBLIC finray_deform finray_fish PRIVATE TBB::tbb)
# The school's neighbour loops take square roots in float lanes: without errno
# to set, GCC vectorises them (sqrtps) instead of calling sqrtf lane by lane.
set_source_files_properties(school.cpp school_bodies.cpp PROPERTIES COMPILE_OPTIONS -fno-math-errno)

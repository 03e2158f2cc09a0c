# PCL stays in the .cpp files of this module (cloud reading, ICP, clustering): never in a public
# header, and in as few translation units as possible (its headers are slow to compile).
sketchnav_add_module(align
  SOURCES
    src/align_mode.cpp
    src/align.cpp
    src/model.cpp
    src/preprocess.cpp
    src/global_search.cpp
    src/icp_pcl.cpp
    src/refine.cpp
    src/alignment_io.cpp
    src/changes.cpp
    src/locate.cpp
    src/cloud_io.cpp
  PUBLIC_DEPS sketchnav::core sketchnav::graph
  PRIVATE_DEPS pcl_common pcl_kdtree pcl_search pcl_filters pcl_features pcl_registration
    pcl_segmentation Ceres::ceres)
target_include_directories(sketchnav_align SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(sketchnav_align PRIVATE ${PCL_DEFINITIONS})

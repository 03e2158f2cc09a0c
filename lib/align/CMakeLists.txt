# PCL stays in the .cpp files of this module (k-d trees, ICP, clustering): never in a public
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
  PUBLIC_DEPS sketchnav::core sketchnav::graph sketchnav::io
  PRIVATE_DEPS pcl_common ${SKETCHNAV_LZ4_LIBRARY} Ceres::ceres)
target_include_directories(sketchnav_align SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(sketchnav_align PRIVATE ${PCL_DEFINITIONS})
# The PCL templates these files use (k-d tree search, Euclidean clustering, ICP) are compiled from
# PCL's headers rather than taken from Debian's precompiled libpcl_search / _kdtree /
# _segmentation: libpcl_segmentation alone drags in pcl_features, _filters, _sample_consensus,
# _ml and _octree, about 220 000 symbol relocations that the dynamic loader resolved at every
# start of sketchnav, even for `--version` (docs/architecture.md, "Start-up").
set_source_files_properties(src/icp_pcl.cpp src/changes.cpp PROPERTIES
  COMPILE_DEFINITIONS PCL_NO_PRECOMPILE)

# Every find_package of the project. Versions are Debian 12's (docs/architecture.md).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
# The product uses OpenCV's core and imgproc only. imgcodecs (whose Debian build links GDAL, HDF5
# and ~130 more libraries) is for tests that write test images; lib/io holds the product's codecs.
if(SKETCHNAV_BUILD_TESTS)
  find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
else()
  find_package(OpenCV REQUIRED COMPONENTS core imgproc)
endif()
# Image codecs of lib/io (libpng-dev, libjpeg62-turbo-dev, libtiff-dev, zlib1g-dev).
find_package(PNG REQUIRED)
find_package(JPEG REQUIRED)
find_package(TIFF 4.5 REQUIRED)
find_package(ZLIB REQUIRED)
find_package(CGAL REQUIRED)
find_package(Ceres 2.1 REQUIRED)
# PCL's VTK config needs MPI::MPI_C to exist (docs/architecture.md).
find_package(MPI COMPONENTS C)
# Only the components lib/align uses; pcl_io is not needed (the cloud readers are ours: they are
# strict about untrusted files) and would pull VTK into the link.
find_package(PCL 1.13 REQUIRED COMPONENTS common kdtree search filters features registration segmentation)

# FLANN's headers (the k-d tree that lib/align compiles from PCL's headers) call LZ4 in their
# index serialisation; liblz4-dev has no CMake config.
find_library(SKETCHNAV_LZ4_LIBRARY NAMES lz4 REQUIRED)

# dxflib ships no CMake config.
find_path(DXFLIB_INCLUDE_DIR dxflib/dl_dxf.h REQUIRED)
find_library(DXFLIB_LIBRARY NAMES dxflib REQUIRED)
add_library(sketchnav_dxflib INTERFACE)
# Exported with the modules (lib/sketch links it), as sketchnav::dxflib.
set_target_properties(sketchnav_dxflib PROPERTIES EXPORT_NAME dxflib)
target_include_directories(sketchnav_dxflib SYSTEM INTERFACE ${DXFLIB_INCLUDE_DIR})
target_link_libraries(sketchnav_dxflib INTERFACE ${DXFLIB_LIBRARY})

if(SKETCHNAV_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(SKETCHNAV_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

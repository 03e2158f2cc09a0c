# File formats read and written by several modules. Images: libpng, libjpeg-turbo and libtiff
# stay private to this module (no codec header in its public headers); BMP and PGM/PPM/PBM are
# decoded here. Point clouds (PCD, PLY, xyz; LZF for PCD binary_compressed): our own strict code.
sketchnav_add_module(io
  SOURCES
    src/cloud_io.cpp
    src/image.cpp
    src/image_header.cpp
    src/png_codec.cpp
    src/jpeg_decode.cpp
    src/tiff_decode.cpp
    src/bmp_decode.cpp
    src/pnm_decode.cpp
  PUBLIC_DEPS sketchnav::core
  PRIVATE_DEPS PNG::PNG JPEG::JPEG TIFF::TIFF ZLIB::ZLIB)

#include "mat_image.hpp"

#include <cstring>

namespace sketchnav::viz {

io::Image ImageFromMat(const cv::Mat& mat) {
  const int type = mat.type();
  SKETCHNAV_CHECK(!mat.empty() &&
                  (type == CV_8UC1 || type == CV_8UC3 || type == CV_8UC4 || type == CV_16UC1));
  io::Image image;
  image.width = mat.cols;
  image.height = mat.rows;
  image.channels = mat.channels();
  image.bit_depth = mat.depth() == CV_16U ? 16 : 8;
  const size_t row_samples = static_cast<size_t>(mat.cols) * image.channels;
  if (image.bit_depth == 16) {
    image.samples16.resize(row_samples * mat.rows);
    for (int r = 0; r < mat.rows; ++r) {
      std::memcpy(image.samples16.data() + r * row_samples, mat.ptr<uint16_t>(r), row_samples * 2);
    }
    return image;
  }
  image.samples8.resize(row_samples * mat.rows);
  for (int r = 0; r < mat.rows; ++r) {
    const uint8_t* in = mat.ptr<uint8_t>(r);
    uint8_t* out = image.samples8.data() + r * row_samples;
    if (image.channels == 1) {
      std::memcpy(out, in, row_samples);
      continue;
    }
    for (size_t i = 0; i < row_samples; i += image.channels) {  // BGR(A) -> RGB(A)
      out[i] = in[i + 2];
      out[i + 1] = in[i + 1];
      out[i + 2] = in[i];
      if (image.channels == 4) out[i + 3] = in[i + 3];
    }
  }
  return image;
}

core::Result<std::string> EncodeMatPng(const cv::Mat& mat, io::PngEffort effort) {
  return io::EncodePng(ImageFromMat(mat), effort);
}

}  // namespace sketchnav::viz

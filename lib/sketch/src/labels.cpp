#include "sketchnav/sketch/labels.hpp"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

namespace sketchnav::sketch {

core::Result<std::string> EncodeLabelsPng(const LabelImage& labels) {
  if (labels.width <= 0 || labels.height <= 0 ||
      labels.pixels.size() != static_cast<size_t>(labels.width) * labels.height) {
    return core::InternalError("label image is empty or inconsistent");
  }
  // cv::Mat over our buffer without a copy; imencode only reads it.
  const cv::Mat mat(labels.height, labels.width, CV_16UC1,
                    const_cast<uint16_t*>(labels.pixels.data()));
  std::vector<uchar> buffer;
  try {
    if (!cv::imencode(".png", mat, buffer)) return core::InternalError("PNG encoding failed");
  } catch (const cv::Exception& e) {
    return core::InternalError(std::string("PNG encoding failed: ") + e.what());
  }
  return std::string(buffer.begin(), buffer.end());
}

core::Result<LabelImage> DecodeLabelsPng(const std::string& bytes, const std::string& source) {
  cv::Mat mat;
  try {
    const cv::Mat raw(1, static_cast<int>(bytes.size()), CV_8UC1, const_cast<char*>(bytes.data()));
    mat = cv::imdecode(raw, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception&) {
    mat.release();
  }
  if (mat.empty()) return core::BadInput("not a readable PNG label image").WithFile(source);
  if (mat.channels() != 1) return core::BadInput("label image must have one channel").WithFile(source);
  if (mat.depth() == CV_8U) mat.convertTo(mat, CV_16U);
  if (mat.depth() != CV_16U) return core::BadInput("label image must be 8 or 16 bit").WithFile(source);
  LabelImage out;
  out.width = mat.cols;
  out.height = mat.rows;
  out.pixels.resize(static_cast<size_t>(mat.cols) * mat.rows);
  for (int r = 0; r < mat.rows; ++r) {
    const uint16_t* row = mat.ptr<uint16_t>(r);
    std::copy(row, row + mat.cols, out.pixels.begin() + static_cast<long>(r) * mat.cols);
  }
  return out;
}

LabelImage RemapLabels(const LabelImage& labels, const std::vector<int>& mapping) {
  LabelImage out = labels;
  for (uint16_t& v : out.pixels) {
    if (v == 0) continue;
    const size_t i = static_cast<size_t>(v) - 1;
    v = (i < mapping.size() && mapping[i] >= 0) ? static_cast<uint16_t>(mapping[i] + 1) : 0;
  }
  return out;
}

}  // namespace sketchnav::sketch

#include "raster_segment.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <numeric>
#include <opencv2/imgproc.hpp>
#include <queue>
#include <utility>
#include <vector>

#include "raster_input.hpp"
#include "sketchnav/core/check.hpp"

namespace sketchnav::sketch::raster {

namespace {

// Walls are at most this thick (m): a run of ink between two free spaces that is longer is a
// block of unexplored space or of the outside, not a wall.
constexpr double kMaxWallThicknessM = 1.0;

// A laser marks the faces it hits, a cell or a few deep (a wall seen from both sides is marked from
// both): occupied cells of an occupancy grid deeper than this (m) from every free cell were never
// seen.
constexpr double kMaxOccupiedDepthM = 0.25;

// Letters of a label on a drawn plan served as an occupancy grid are at least this tall (m);
// lower rows of short pieces (a broken wall, chair legs) are not text.
constexpr double kMinGridLetterHeightM = 0.15;

// An occupancy grid without unknown cells whose occupied cells are less than this share of the
// picture is a drawing served with a map_server YAML.
constexpr double kMaxDrawnInkShare = 0.25;

// Calls fn(row, c0, c1) for every horizontal run [c0, c1) of nonzero pixels of `mask` (CV_8U).
template <typename Fn>
void ForEachRowRun(const cv::Mat& mask, Fn&& fn) {
  for (int r = 0; r < mask.rows; ++r) {
    const uint8_t* in = mask.ptr<uint8_t>(r);
    int c = 0;
    while (c < mask.cols) {
      if (!in[c]) {
        ++c;
        continue;
      }
      int e = c;
      while (e < mask.cols && in[e]) ++e;
      fn(r, c, e);
      c = e;
    }
  }
}

// Calls fn(col, r0, r1) for every vertical run [r0, r1) of nonzero pixels of `mask` (CV_8U),
// scanning row by row (cache-friendly): a run is reported when it ends.
template <typename Fn>
void ForEachColumnRun(const cv::Mat& mask, Fn&& fn) {
  std::vector<int> run_start(static_cast<size_t>(mask.cols), -1);
  for (int r = 0; r < mask.rows; ++r) {
    const uint8_t* in = mask.ptr<uint8_t>(r);
    for (int c = 0; c < mask.cols; ++c) {
      int& start = run_start[static_cast<size_t>(c)];
      if (in[c]) {
        if (start < 0) start = r;
      } else if (start >= 0) {
        fn(c, start, r);
        start = -1;
      }
    }
  }
  for (int c = 0; c < mask.cols; ++c) {
    if (run_start[static_cast<size_t>(c)] >= 0) fn(c, run_start[static_cast<size_t>(c)], mask.rows);
  }
}

// Median of a histogram of widths (bin i = width i), or -1 when it is empty.
int HistogramMedian(const std::vector<int64_t>& hist) {
  const int64_t total = std::accumulate(hist.begin(), hist.end(), int64_t{0});
  if (total == 0) return -1;
  int64_t acc = 0;
  for (size_t w = 0; w < hist.size(); ++w) {
    acc += hist[w];
    if (2 * acc >= total) return static_cast<int>(w);
  }
  return static_cast<int>(hist.size()) - 1;
}

// Median stroke width of the ink, in pixels: for every ink pixel the shorter of its horizontal and
// vertical run, counted where the longer run is at least three times as long (a pixel of a
// stroke, not of a compact blob: furniture and pillars of a SLAM map would otherwise pass for
// thick walls) and the shorter one is at most `max_wall_px` (longer runs between two spaces are
// blocks of unexplored space or of the outside, which exports that paint everything but free
// space black are full of). Walls dominate by area, so thin drawing lines do not move the median.
// The estimate is the thinner of the median over the strokes whose shorter run has free space
// (`free`, CV_8U nonzero) at both ends - walls between two spaces, which such an export leaves as
// drawn - and the median over all strokes (a SLAM map sees most walls from one side only, and
// thinner). All ink pixels count when none is in a stroke.
int MedianStrokeWidth(const cv::Mat& ink, const cv::Mat& free, int max_wall_px) {
  const int rows = ink.rows;
  const int cols = ink.cols;
  // Run lengths through each ink pixel; the top bit marks a run with free space at both ends.
  constexpr uint16_t kBetweenFree = 0x8000;
  constexpr int kMaxRun = 0x7FFF;
  cv::Mat hrun(rows, cols, CV_16U, cv::Scalar(0));
  ForEachRowRun(ink, [&](int r, int c0, int c1) {
    const uint8_t* f = free.ptr<uint8_t>(r);
    const bool between = c0 > 0 && c1 < cols && f[c0 - 1] && f[c1];
    uint16_t* h = hrun.ptr<uint16_t>(r);
    const uint16_t v =
        static_cast<uint16_t>(std::min(c1 - c0, kMaxRun) | (between ? kBetweenFree : 0));
    for (int k = c0; k < c1; ++k) h[k] = v;
  });
  std::vector<int64_t> hist_between(257, 0);
  std::vector<int64_t> hist_strokes(257, 0);
  std::vector<int64_t> hist_all(257, 0);
  ForEachColumnRun(ink, [&](int c, int start, int end_row) {
    const int len = end_row - start;
    const bool v_between = start > 0 && end_row < rows && free.ptr<uint8_t>(start - 1)[c] &&
                           free.ptr<uint8_t>(end_row)[c];
    for (int r = start; r < end_row; ++r) {
      const int hv = hrun.at<uint16_t>(r, c);
      const int h = hv & kMaxRun;
      const int w = std::min<int>(len, h);
      const size_t bin = static_cast<size_t>(std::min(w, 256));
      ++hist_all[bin];
      if (std::max(len, h) < 3 * w || w > max_wall_px) continue;
      ++hist_strokes[bin];
      if (len <= h ? v_between : (hv & kBetweenFree) != 0) ++hist_between[bin];
    }
  });
  const int strokes = HistogramMedian(hist_strokes);
  if (strokes < 0) return std::max(0, HistogramMedian(hist_all));
  const int between = HistogramMedian(hist_between);
  return between < 0 ? strokes : std::min(strokes, between);
}

// Morphological closing / opening of a 0/255 mask by a k x k square (any k >= 1), without the
// half-pixel shift of even sizes: the second step uses the reflected anchor.
void Close(cv::Mat& mask, int k) {
  if (k <= 1) return;
  const cv::Mat se = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(k, k));
  const cv::Point a(k / 2, k / 2);
  const cv::Point b(k - 1 - k / 2, k - 1 - k / 2);
  cv::dilate(mask, mask, se, a, 1, cv::BORDER_CONSTANT, cv::Scalar(0));
  cv::erode(mask, mask, se, b, 1, cv::BORDER_CONSTANT, cv::Scalar(255));
}
void Open(cv::Mat& mask, int k) {
  if (k <= 1) return;
  const cv::Mat se = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(k, k));
  const cv::Point a(k / 2, k / 2);
  const cv::Point b(k - 1 - k / 2, k - 1 - k / 2);
  cv::erode(mask, mask, se, a, 1, cv::BORDER_CONSTANT, cv::Scalar(0));
  cv::dilate(mask, mask, se, b, 1, cv::BORDER_CONSTANT, cv::Scalar(0));
}

// Connected components of `mask` (8-connected) whose area is below `max_area_px` and whose
// bounding box is below `max_extent_px` on both sides are cleared in `mask` and set in `cleared`.
void RemoveSmallComponents(cv::Mat& mask, int64_t max_area_px, int max_extent_px,
                           cv::Mat* cleared) {
  cv::Mat lab;
  cv::Mat stats;
  cv::Mat centroids;
  const int n = cv::connectedComponentsWithStats(mask, lab, stats, centroids, 8, CV_32S);
  std::vector<uint8_t> drop(static_cast<size_t>(n), 0);
  bool any = false;
  for (int i = 1; i < n; ++i) {
    const int64_t area = stats.at<int>(i, cv::CC_STAT_AREA);
    const int w = stats.at<int>(i, cv::CC_STAT_WIDTH);
    const int h = stats.at<int>(i, cv::CC_STAT_HEIGHT);
    if (area < max_area_px && w < max_extent_px && h < max_extent_px) {
      drop[static_cast<size_t>(i)] = 1;
      any = true;
    }
  }
  if (!any) return;
  for (int r = 0; r < mask.rows; ++r) {
    const int* l = lab.ptr<int>(r);
    uint8_t* m = mask.ptr<uint8_t>(r);
    uint8_t* c = cleared ? cleared->ptr<uint8_t>(r) : nullptr;
    for (int k = 0; k < mask.cols; ++k) {
      if (drop[static_cast<size_t>(l[k])]) {
        m[k] = 0;
        if (c) c[k] = 255;
      }
    }
  }
}

// Sets back in `opened` the pieces that an opening removed from `before` (both CV_8U 0/255) that
// are wall strokes, not drawing lines: an 8-connected piece that is straight and at least
// `min_length_px` long (a pixel count at most 1.25 times its bounding box's longer side plus 2:
// one pixel per step along a line, whatever its direction), or whose pixels lie, at least 90 %
// of them, on horizontal or vertical runs of at least `min_run_px` (walls and their jogs; a
// swing arc has long runs only near its two ends, and its leaf is a quarter of the symbol).
void RestoreWallStrokes(const cv::Mat& before, int min_length_px, int min_run_px, cv::Mat& opened) {
  const cv::Mat removed = before & ~opened;
  cv::Mat lab;
  cv::Mat stats;
  cv::Mat centroids;
  const int n = cv::connectedComponentsWithStats(removed, lab, stats, centroids, 8, CV_32S);
  if (n <= 1) return;
  // Pixels of each piece on long runs.
  cv::Mat on_run(removed.size(), CV_8U, cv::Scalar(0));
  ForEachRowRun(removed, [&](int r, int c0, int c1) {
    if (c1 - c0 >= min_run_px)
      std::fill(on_run.ptr<uint8_t>(r) + c0, on_run.ptr<uint8_t>(r) + c1, 1);
  });
  ForEachColumnRun(removed, [&](int c, int r0, int r1) {
    if (r1 - r0 >= min_run_px) {
      for (int r = r0; r < r1; ++r) on_run.ptr<uint8_t>(r)[c] = 1;
    }
  });
  std::vector<int> run_px(static_cast<size_t>(n), 0);
  for (int r = 0; r < removed.rows; ++r) {
    const int* l = lab.ptr<int>(r);
    const uint8_t* o = on_run.ptr<uint8_t>(r);
    for (int c = 0; c < removed.cols; ++c) run_px[static_cast<size_t>(l[c])] += o[c];
  }
  std::vector<uint8_t> keep(static_cast<size_t>(n), 0);
  bool any = false;
  for (int i = 1; i < n; ++i) {
    const int len =
        std::max(stats.at<int>(i, cv::CC_STAT_WIDTH), stats.at<int>(i, cv::CC_STAT_HEIGHT));
    const int area = stats.at<int>(i, cv::CC_STAT_AREA);
    const bool straight = len >= min_length_px && 4 * area <= 5 * len + 8;
    const bool orthogonal = 10 * run_px[static_cast<size_t>(i)] >= 9 * area;
    if (straight || orthogonal) {
      keep[static_cast<size_t>(i)] = 1;
      any = true;
    }
  }
  if (!any) return;
  for (int r = 0; r < opened.rows; ++r) {
    const int* l = lab.ptr<int>(r);
    uint8_t* o = opened.ptr<uint8_t>(r);
    for (int c = 0; c < opened.cols; ++c) {
      if (keep[static_cast<size_t>(l[c])]) o[c] = 255;
    }
  }
}

// Collects the component of nonzero pixels of `mask` (CV_8U, continuous) containing pixel
// index `seed` (4- or 8-connected, within the image), clearing them in `mask` as it goes; the
// pixel indices go to `out` (cleared first) in breadth-first order. Cost: the component's size.
void TakeComponent(cv::Mat& mask, int seed, int connectivity, std::vector<int>* out) {
  const int rows = mask.rows;
  const int cols = mask.cols;
  uint8_t* m = mask.ptr<uint8_t>(0);
  out->clear();
  out->push_back(seed);
  m[seed] = 0;
  for (size_t head = 0; head < out->size(); ++head) {
    const int i = (*out)[head];
    const int r = i / cols;
    const int c = i % cols;
    for (int dr = -1; dr <= 1; ++dr) {
      if (r + dr < 0 || r + dr >= rows) continue;
      for (int dc = -1; dc <= 1; ++dc) {
        if ((dr == 0 && dc == 0) || c + dc < 0 || c + dc >= cols) continue;
        if (connectivity == 4 && dr != 0 && dc != 0) continue;
        const int q = i + dr * cols + dc;
        if (m[q]) {
          m[q] = 0;
          out->push_back(q);
        }
      }
    }
  }
}

// Calls fn(pixel indices, bounding box) for every connected component (4- or 8-connected) of the
// nonzero pixels of `mask` (CV_8U, continuous) whose bounding box is narrower than `max_px` both
// ways and whose area is below `max_area_px` (see SetSmallComponents).
// SetSmallComponents: sets `value` in `target` (CV_8U, continuous, same size as `mask`) on every
// connected component (4- or 8-connected) of the nonzero pixels of `mask` whose bounding box is
// narrower than `max_px` both ways and whose area is below `max_area_px`; with `skip_border`,
// components touching the image border are left. Only pixels whose horizontal and vertical runs in
// `mask` are both shorter than `max_px` can lie in such a component, so the search visits those
// alone: two linear scans plus the candidates (much cheaper than labelling every component).
template <typename Fn>
void ForSmallComponents(const cv::Mat& mask, int max_px, int connectivity, bool skip_border,
                        int64_t max_area_px, Fn&& fn) {
  const int rows = mask.rows;
  const int cols = mask.cols;
  // Bits: 1 = in the mask, 2 = its horizontal run is short, 4 = its vertical run is short; a
  // candidate has all three (7). Only short runs are written, so the strided column pass touches
  // few pixels.
  cv::Mat cand(rows, cols, CV_8U, cv::Scalar(0));
  ForEachRowRun(mask, [&](int r, int c0, int c1) {
    const bool border = c0 == 0 || c1 == cols;
    const uint8_t v = (c1 - c0 < max_px && !(skip_border && border)) ? 3 : 1;
    uint8_t* cd = cand.ptr<uint8_t>(r);
    for (int k = c0; k < c1; ++k) cd[k] = v;
  });
  ForEachColumnRun(mask, [&](int c, int start, int end_row) {
    const bool border = start == 0 || end_row == rows;
    if (end_row - start < max_px && !(skip_border && border)) {
      for (int r = start; r < end_row; ++r) cand.ptr<uint8_t>(r)[c] |= 4;
    }
  });
  // Components of candidates; one next to a non-candidate pixel of the mask is part of a larger
  // component.
  cv::Mat todo = cand == 7;
  SKETCHNAV_CHECK(cand.isContinuous() && todo.isContinuous());
  const uint8_t* cd = cand.ptr<uint8_t>(0);
  uint8_t* td = todo.ptr<uint8_t>(0);
  std::vector<int> comp;
  const int npx = rows * cols;
  for (int i = 0; i < npx; ++i) {
    if (!td[i]) continue;
    TakeComponent(todo, i, connectivity, &comp);
    bool small = static_cast<int64_t>(comp.size()) < max_area_px;
    int r0 = rows, r1 = -1, c0 = cols, c1 = -1;
    for (size_t k = 0; k < comp.size() && small; ++k) {
      const int p = comp[k];
      const int r = p / cols;
      const int c = p % cols;
      r0 = std::min(r0, r);
      r1 = std::max(r1, r);
      c0 = std::min(c0, c);
      c1 = std::max(c1, c);
      for (int dr = -1; dr <= 1 && small; ++dr) {
        if (r + dr < 0 || r + dr >= rows) continue;
        for (int dc = -1; dc <= 1; ++dc) {
          if (c + dc < 0 || c + dc >= cols) continue;
          if (connectivity == 4 && dr != 0 && dc != 0) continue;
          const uint8_t q = cd[p + dr * cols + dc];
          if (q != 0 && q != 7) {
            small = false;
            break;
          }
        }
      }
    }
    if (!small || r1 - r0 + 1 >= max_px || c1 - c0 + 1 >= max_px) continue;
    fn(comp, cv::Rect(c0, r0, c1 - c0 + 1, r1 - r0 + 1));
  }
}

void SetSmallComponents(const cv::Mat& mask, int max_px, int connectivity, bool skip_border,
                        int64_t max_area_px, cv::Mat& target, uint8_t value) {
  SKETCHNAV_CHECK(target.isContinuous() && target.size() == mask.size());
  uint8_t* out = target.ptr<uint8_t>(0);
  ForSmallComponents(mask, max_px, connectivity, skip_border, max_area_px,
                     [&](const std::vector<int>& comp, const cv::Rect&) {
                       for (const int p : comp) out[p] = value;
                     });
}

// Clears from `ink` (CV_8U 0/255, continuous) every 8-connected component at most
// `max_extent_px` long (bounding box) of whose ink as drawn (`drawn`, before pockets were filled:
// the counters of letters) an opening by `open_px` keeps less than half: a free-standing drawing
// made of thin lines (a letter of a coarse plan keeps a few pixels where its strokes meet). Only
// the small components are visited, each in its bounding box.
void RemoveThinDrawings(int max_extent_px, int open_px, const cv::Mat& drawn, cv::Mat& ink) {
  SKETCHNAV_CHECK(drawn.isContinuous() && ink.isContinuous());
  const int cols = ink.cols;
  const uint8_t* dp = drawn.ptr<uint8_t>(0);
  std::vector<int> drop;
  ForSmallComponents(ink, max_extent_px + 1, 8, false, std::numeric_limits<int64_t>::max(),
                     [&](const std::vector<int>& comp, const cv::Rect& box) {
                       cv::Mat own(box.height + 2, box.width + 2, CV_8U, cv::Scalar(0));
                       int drawn_px = 0;
                       for (const int p : comp) {
                         if (!dp[p]) continue;
                         ++drawn_px;
                         own.at<uint8_t>(p / cols - box.y + 1, p % cols - box.x + 1) = 255;
                       }
                       Open(own, open_px);
                       if (2 * cv::countNonZero(own) < drawn_px) {
                         drop.insert(drop.end(), comp.begin(), comp.end());
                       }
                     });
  uint8_t* ip = ink.ptr<uint8_t>(0);
  for (const int p : drop) ip[p] = 0;
}

// 1D squared distance transform of f (lower envelope of parabolas, Felzenszwalb & Huttenlocher
// 2012), in double: float loses the envelope's breakpoints beyond a few thousand pixels (the
// cause of OpenCV 4.6's DIST_MASK_PRECISE errors on wide images). `v`, `z` are scratch of size
// n and n + 1.
void EnvelopeRow(const double* f, float* out, int n, int* v, double* z) {
  int k = 0;
  v[0] = 0;
  z[0] = -1e300;
  z[1] = 1e300;
  for (int q = 1; q < n; ++q) {
    const double fq = f[q] + static_cast<double>(q) * q;
    double s = 0.0;
    while (true) {
      const int p = v[k];
      s = (fq - (f[p] + static_cast<double>(p) * p)) / (2.0 * (q - p));
      if (s > z[k] || k == 0) break;
      --k;
    }
    if (s <= z[k]) {  // k == 0 and the new parabola is lower everywhere
      v[0] = q;
      z[0] = -1e300;
      z[1] = 1e300;
      continue;
    }
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = 1e300;
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < q) ++k;
    const double d = q - v[k];
    out[q] = static_cast<float>(std::sqrt(d * d + f[v[k]]));
  }
}

// Union-find over basin ids, with the peak clearance of each set, whether it reaches the image
// border (the outside of a drawing) and, per root, the roots it is kept apart from by a gap in a
// wall (decided once, where the two first meet).
struct Basins {
  std::vector<int> parent;
  std::vector<float> peak;
  std::vector<uint8_t> outside;
  std::vector<std::vector<int>> wall_gaps;

  int Add(float p) {
    parent.push_back(static_cast<int>(parent.size()));
    peak.push_back(p);
    outside.push_back(0);
    wall_gaps.emplace_back();
    return parent.back();
  }
  int Find(int x) {
    while (parent[static_cast<size_t>(x)] != x) {
      parent[static_cast<size_t>(x)] = parent[static_cast<size_t>(parent[static_cast<size_t>(x)])];
      x = parent[static_cast<size_t>(x)];
    }
    return x;
  }
  bool WallGap(int a, int b) const {
    const std::vector<int>& g = wall_gaps[static_cast<size_t>(a)];
    return std::find(g.begin(), g.end(), b) != g.end();
  }
  void AddWallGap(int a, int b) {
    wall_gaps[static_cast<size_t>(a)].push_back(b);
    wall_gaps[static_cast<size_t>(b)].push_back(a);
  }
  // Joins b into a (roots); the lower id stays the root for determinism. The wall gaps of b
  // become the root's.
  int Union(int a, int b) {
    if (b < a) std::swap(a, b);
    parent[static_cast<size_t>(b)] = a;
    peak[static_cast<size_t>(a)] =
        std::max(peak[static_cast<size_t>(a)], peak[static_cast<size_t>(b)]);
    outside[static_cast<size_t>(a)] |= outside[static_cast<size_t>(b)];
    std::vector<int> moved;
    moved.swap(wall_gaps[static_cast<size_t>(b)]);
    std::vector<int>& mine = wall_gaps[static_cast<size_t>(a)];
    for (const int q : moved) {
      std::vector<int>& theirs = wall_gaps[static_cast<size_t>(q)];
      theirs.erase(std::remove(theirs.begin(), theirs.end(), b), theirs.end());
      if (q == a) continue;
      if (std::find(mine.begin(), mine.end(), q) == mine.end()) {
        mine.push_back(q);
        theirs.push_back(a);
      }
    }
    mine.erase(std::remove(mine.begin(), mine.end(), b), mine.end());
    return a;
  }
};

// Text: which of `boxes` are letter-sized (longer side below `letter_px`, height at least
// `min_height_px`) with another such box beside it on the same line (a gap at most the taller one's
// height, overlapping in y by at least half the shorter one's height).
std::vector<bool> TextBoxes(const std::vector<cv::Rect>& boxes, double letter_px,
                            int min_height_px) {
  std::vector<bool> text(boxes.size(), false);
  std::vector<size_t> letters;
  for (size_t i = 0; i < boxes.size(); ++i) {
    if (std::max(boxes[i].width, boxes[i].height) < letter_px && boxes[i].height >= min_height_px) {
      letters.push_back(i);
    }
  }
  std::sort(letters.begin(), letters.end(), [&](size_t a, size_t b) {
    return std::make_pair(boxes[a].x, a) < std::make_pair(boxes[b].x, b);
  });
  for (size_t u = 0; u < letters.size(); ++u) {
    const cv::Rect& a = boxes[letters[u]];
    for (size_t v = u + 1; v < letters.size(); ++v) {
      const cv::Rect& b = boxes[letters[v]];
      const int gap_max = std::max(a.height, b.height);
      if (b.x > a.x + a.width + gap_max) break;
      const int overlap = std::min(a.y + a.height, b.y + b.height) - std::max(a.y, b.y);
      if (2 * overlap >= std::min(a.height, b.height)) text[letters[u]] = text[letters[v]] = true;
    }
  }
  return text;
}

// The obstacles of an occupancy grid (Segmentation::obstacles) among its occupied cells `seen`
// (CV_8U 0/255): every 8-connected piece but text (TextBoxes, letters below `letter_px` and at
// least `min_letter_px` tall) and but thin curved lines (the door swings of a drawing served as a
// grid): what an opening by `line_px` + 1 takes from a piece larger than `max_speck_px` pixels
// is left out where it is a line at least `min_length_px` long, not a wall stroke
// (RestoreWallStrokes with `min_length_px`, `min_run_px`) and not a fringe along what stays.
// Specks stay: a table leg is a few cells.
cv::Mat GridObstacles(const cv::Mat& seen, int line_px, double letter_px, int min_letter_px,
                      std::int64_t max_speck_px, int min_length_px, int min_run_px) {
  cv::Mat labels;
  cv::Mat stats;
  cv::Mat centroids;
  const int n = cv::connectedComponentsWithStats(seen, labels, stats, centroids, 8, CV_32S);
  std::vector<cv::Rect> boxes;
  for (int k = 1; k < n; ++k) {
    boxes.emplace_back(stats.at<int>(k, cv::CC_STAT_LEFT), stats.at<int>(k, cv::CC_STAT_TOP),
                       stats.at<int>(k, cv::CC_STAT_WIDTH), stats.at<int>(k, cv::CC_STAT_HEIGHT));
  }
  const std::vector<bool> text = TextBoxes(boxes, letter_px, min_letter_px);
  // 0: text, 1: a speck, 2: any other piece.
  std::vector<uint8_t> kind(static_cast<size_t>(n), 0);
  for (int k = 1; k < n; ++k) {
    if (text[static_cast<size_t>(k - 1)]) continue;
    kind[static_cast<size_t>(k)] = stats.at<int>(k, cv::CC_STAT_AREA) <= max_speck_px ? 1 : 2;
  }
  cv::Mat pieces(seen.size(), CV_8U, cv::Scalar(0));
  cv::Mat specks(seen.size(), CV_8U, cv::Scalar(0));
  for (int r = 0; r < seen.rows; ++r) {
    const int* l = labels.ptr<int>(r);
    uint8_t* p = pieces.ptr<uint8_t>(r);
    uint8_t* sp = specks.ptr<uint8_t>(r);
    for (int c = 0; c < seen.cols; ++c) {
      const uint8_t k = kind[static_cast<size_t>(l[c])];
      p[c] = k == 2 ? 255 : 0;
      sp[c] = k == 1 ? 255 : 0;
    }
  }
  if (line_px >= 1) {
    const cv::Mat before = pieces.clone();
    Open(pieces, line_px + 1);
    RestoreWallStrokes(before, min_length_px, min_run_px, pieces);
    // What else the opening took goes only where it is a line of some length that runs free of
    // what stays: short spurs come back, and so do the thin fringes along a wall's face (most of
    // their pixels touch the wall), while a door swing touches the wall only at its ends.
    const cv::Mat removed = before & ~pieces;
    cv::Mat near_kept;
    cv::dilate(pieces, near_kept, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(3, 3)));
    const int m = cv::connectedComponentsWithStats(removed, labels, stats, centroids, 8, CV_32S);
    std::vector<int> touching(static_cast<size_t>(m), 0);
    for (int r = 0; r < seen.rows; ++r) {
      const int* l = labels.ptr<int>(r);
      const uint8_t* nk = near_kept.ptr<uint8_t>(r);
      for (int c = 0; c < seen.cols; ++c) {
        if (l[c] > 0 && nk[c]) ++touching[static_cast<size_t>(l[c])];
      }
    }
    std::vector<uint8_t> back(static_cast<size_t>(m), 0);
    for (int k = 1; k < m; ++k) {
      const int extent =
          std::max(stats.at<int>(k, cv::CC_STAT_WIDTH), stats.at<int>(k, cv::CC_STAT_HEIGHT));
      const bool fringe =
          2 * touching[static_cast<size_t>(k)] >= stats.at<int>(k, cv::CC_STAT_AREA);
      back[static_cast<size_t>(k)] = extent < min_length_px || fringe ? 255 : 0;
    }
    for (int r = 0; r < seen.rows; ++r) {
      const int* l = labels.ptr<int>(r);
      uint8_t* p = pieces.ptr<uint8_t>(r);
      for (int c = 0; c < seen.cols; ++c) p[c] |= back[static_cast<size_t>(l[c])];
    }
  }
  return pieces | specks;
}

// Whether the free pixels of the padded clearance grid `lv` (quarter pixels, 0 = not free; rows
// x `cols`, every border pixel 0) meet at pixel `p` through a gap in a wall, the way a door or
// an opening cuts a wall between two spaces:
// - the shortest chord through p (32 directions) is at most `max_chord_px` long;
// - at both of its ends the obstacle is a wall's end: across the chord, at one and at three
//   pixels deep, at most `max_jamb_px` thick and as thick at both depths (give or take two
//   pixels), with free space beyond it on both sides of the wall for at least `side_px`, and the
//   wall goes on along the chord's line for one and a half times that thickness (a chord that
//   crosses a wall end at a slant, between staggered doors across a corridor, leaves it sooner);
// - on both sides of the wall the space is wider than the gap: a line parallel to the chord,
//   `side_px` beyond the jambs, runs free for 10 % and a pixel more than the chord (where a
//   corridor joins another, the mouth is as wide as the corridor).
// Along a corridor, in a room narrowed by furniture or at a stub of wall, one end at least is a
// long wall or a deep block.
bool GapInWall(const uint16_t* lv, int rows, int cols, int p, double max_chord_px,
               double max_jamb_px, double side_px) {
  constexpr int kDirections = 32;
  const double pr = p / cols;
  const double pc = p % cols;
  auto free_at = [&](double r, double c) {
    const int ri = static_cast<int>(std::lround(r));
    const int ci = static_cast<int>(std::lround(c));
    if (ri < 0 || ci < 0 || ri >= rows || ci >= cols) return false;
    return lv[static_cast<size_t>(ri) * static_cast<size_t>(cols) + static_cast<size_t>(ci)] > 0;
  };
  // Distance from (r, c) along (dr, dc), in half-pixel steps, to the first position whose pixel
  // is (`want_free`) or is not free; `limit` + 1 when there is none within `limit`.
  auto run = [&](double r, double c, double dr, double dc, bool want_free, double limit) {
    for (double s = 0.5; s <= limit; s += 0.5) {
      if (free_at(r + s * dr, c + s * dc) == want_free) return s;
    }
    return limit + 1.0;
  };
  double chord = std::numeric_limits<double>::infinity();
  double chord_plus = 0.0;
  int chord_k = 0;
  for (int k = 0; k < kDirections; ++k) {
    const double a = M_PI * k / kDirections;
    const double dr = std::sin(a), dc = std::cos(a);
    const double plus = run(pr, pc, dr, dc, false, max_chord_px + 1.0);
    if (plus >= chord) continue;
    const double minus = run(pr, pc, -dr, -dc, false, max_chord_px + 1.0);
    if (plus + minus < chord) {
      chord = plus + minus;
      chord_plus = plus;
      chord_k = k;
    }
  }
  if (chord > max_chord_px) return false;
  const double a = M_PI * chord_k / kDirections;
  const double ur = std::sin(a), uc = std::cos(a);  // along the chord
  const double nr = uc, nc = -ur;                   // across it
  // How far the jambs reach from the chord's line on either side of the wall.
  double reach[2] = {0.0, 0.0};
  for (const double e : {chord_plus, -(chord - chord_plus)}) {
    const double sign = e > 0.0 ? 1.0 : -1.0;
    double thickness = 0.0;
    double first = -1.0;
    for (const double depth : {1.0, 3.0}) {
      const double r = pr + (e + sign * (depth - 0.5)) * ur;
      const double c = pc + (e + sign * (depth - 0.5)) * uc;
      if (free_at(r, c)) return false;  // a thin wall across the chord, or a small blob
      const double fwd = run(r, c, nr, nc, true, max_jamb_px + 1.0);
      const double back = run(r, c, -nr, -nc, true, max_jamb_px + 1.0);
      thickness = std::max(thickness, fwd + back - 1.0);
      // A wall's end is as thick deeper in; a corner cut at a slant (of furniture, of a block
      // of unknown space) grows thicker.
      if (first < 0.0) first = thickness;
      if (thickness > max_jamb_px || thickness > first + 2.0) return false;
      // Free space beyond the jamb on both sides of the wall, not a pocket in it.
      if (run(r + fwd * nr, c + fwd * nc, nr, nc, false, side_px) <= side_px ||
          run(r - back * nr, c - back * nc, -nr, -nc, false, side_px) <= side_px) {
        return false;
      }
      reach[0] = std::max(reach[0], fwd);
      reach[1] = std::max(reach[1], back);
    }
    const double along =
        run(pr + e * ur, pc + e * uc, sign * ur, sign * uc, true, 1.5 * thickness + 1.0) - 0.5;
    if (along < 1.5 * thickness) return false;
  }
  for (int side = 0; side < 2; ++side) {
    const double sign = side == 0 ? 1.0 : -1.0;
    const double r = pr + sign * (reach[side] + side_px) * nr;
    const double c = pc + sign * (reach[side] + side_px) * nc;
    if (!free_at(r, c)) return false;
    const double need = 1.1 * chord + 1.0;
    const double plus = run(r, c, ur, uc, false, need);
    if (plus + run(r, c, -ur, -uc, false, need) < need) return false;
  }
  return true;
}

// Floods `domain` (CV_8U 0/255) from its clearance maxima at `res` metres per pixel (steps 6 and
// 7 of SegmentPlan): `labels` (CV_32S) gets 1-based basin ids numbered by first pixel in
// row-major order, 0 outside the domain. `bias_px` is added to every clearance in the door test
// (a coarse grid whose cells are free only when wholly free underestimates clearances by about
// half a cell). Returns the number of basins.
int FloodDomain(const cv::Mat& domain, double res, double bias_px, const RasterOptions& o,
                cv::Mat* labels) {
  const int rows = domain.rows;
  const int cols = domain.cols;
  // Clearance in quarter pixels, with a border of zeros so that neighbours need no bounds checks.
  cv::Mat padded_domain;
  cv::copyMakeBorder(domain, padded_domain, 1, 1, 1, 1, cv::BORDER_CONSTANT, cv::Scalar(0));
  cv::Mat level;
  {
    // Our own exact transform: OpenCV 4.6's DIST_MASK_PRECISE is wrong for images wider
    // than 4096 px (non-zero distances on zero pixels).
    const cv::Mat dt = ExactDistance(padded_domain);
    dt.convertTo(level, CV_16U, 4.0);  // rounds; monotone in the clearance
  }
  padded_domain.release();
  constexpr float kLevelsPerPx = 4.0f;
  const int pcols = cols + 2;
  const size_t ppx = static_cast<size_t>(rows + 2) * static_cast<size_t>(pcols);
  SKETCHNAV_CHECK(level.isContinuous());
  const uint16_t* lv = level.ptr<uint16_t>(0);
  double max_level = 0.0;
  cv::minMaxLoc(level, nullptr, &max_level);
  const int levels = static_cast<int>(max_level);

  // 6. Max-tree flooding in decreasing clearance, refusing merges at doors.
  std::vector<int> level_count(static_cast<size_t>(levels) + 1, 0);
  for (size_t i = 0; i < ppx; ++i) ++level_count[lv[i]];
  level_count[0] = 0;  // not free space
  // Start offsets, highest level first; within a level ascending pixel index (stable).
  std::vector<int> start(static_cast<size_t>(levels) + 1, 0);
  *labels = cv::Mat(rows, cols, CV_32S, cv::Scalar(0));
  {
    int acc = 0;
    for (int l = levels; l >= 1; --l) {
      start[static_cast<size_t>(l)] = acc;
      acc += level_count[static_cast<size_t>(l)];
    }
    std::vector<int> order(static_cast<size_t>(acc));
    {
      std::vector<int> fill = start;
      for (size_t i = 0; i < ppx; ++i) {
        if (lv[i] > 0) order[static_cast<size_t>(fill[lv[i]]++)] = static_cast<int>(i);
      }
    }
    // Flood level by level (a hierarchical queue): inside a level, labels spread breadth-first
    // from the pixels next to labelled ones, so plateaus (door channels in thick walls) split
    // at their middle; each pixel takes the label of its highest neighbour (steepest ascent).
    // lab: -1 unvisited, -2 queued, >= 0 basin id.
    std::vector<int> lab(ppx, -1);
    Basins basins;
    // Clear width of a passage whose centre has clearance L quarter pixels: about 2 L / 4 - 1 px.
    const double max_door_px = o.max_door_width_m / res + 0.5;
    const float ratio = static_cast<float>(o.door_narrowing_ratio);
    // Gaps in walls: openings up to max_opening_width_m between jambs up to max_jamb_depth_m
    // deep (a coarse grid thickens walls by up to a cell on each side), with free space at least
    // 0.3 m beyond them, that narrow by at least half a pixel from both basins.
    // Lengths are capped at the image's size, where longer ones change nothing.
    const double side_px = static_cast<double>(rows + cols);
    const bool wall_gaps = o.max_jamb_depth_m > 0.0;
    const double max_opening_px =
        std::min(side_px, std::max(o.max_opening_width_m, o.max_door_width_m) / res + 0.5);
    const double max_jamb_px = std::min(side_px, o.max_jamb_depth_m / res + 1.0 + 4.0 * bias_px);
    const double beyond_px = std::min(side_px, std::max(2.0, 0.3 / res));
    constexpr float kMinGapDropPx = 0.5f;
    const int offsets[4] = {-pcols, -1, 1, pcols};
    auto assign = [&](int p) {
      const float d = lv[p] / kLevelsPerPx + static_cast<float>(bias_px);
      int mine = -1;
      int best = -1;
      for (const int off : offsets) {
        const int q = p + off;
        if (lab[static_cast<size_t>(q)] >= 0 && lv[q] > best) {
          best = lv[q];
          mine = lab[static_cast<size_t>(q)];
        }
      }
      mine = mine < 0 ? basins.Add(d) : basins.Find(mine);
      // The image border is (within half a pixel) the nearest obstacle of a pixel of the outside.
      const int pr = p / pcols;
      const int pc = p % pcols;
      const int border = std::min(std::min(pr, rows + 1 - pr), std::min(pc, cols + 1 - pc));
      if (border * kLevelsPerPx <= lv[p] + 2) basins.outside[static_cast<size_t>(mine)] = 1;
      for (const int off : offsets) {
        const int q = p + off;
        if (lab[static_cast<size_t>(q)] < 0) continue;
        const int root = basins.Find(lab[static_cast<size_t>(q)]);
        if (root == mine) continue;
        // A door: the passage is narrow and narrower than both basins; or a gap in a wall
        // that narrows from both, decided where the two basins first meet (their saddle).
        const float lower_peak = std::min(basins.peak[static_cast<size_t>(mine)],
                                          basins.peak[static_cast<size_t>(root)]);
        bool door = 2.0 * d - 1.0 <= max_door_px && d <= ratio * lower_peak;
        // A space never joins the outside through a door-wide passage that narrows from it
        // (an entrance at the end of a corridor nearly as wide as the door).
        if (!door && 2.0 * d - 1.0 <= max_door_px && d + kMinGapDropPx <= lower_peak &&
            (basins.outside[static_cast<size_t>(mine)] ||
             basins.outside[static_cast<size_t>(root)])) {
          door = true;
        }
        if (!door && wall_gaps && 2.0 * d - 1.0 <= max_opening_px &&
            d + kMinGapDropPx <= lower_peak) {
          door = basins.WallGap(mine, root);
          if (!door && GapInWall(lv, rows + 2, pcols, p, max_opening_px, max_jamb_px, beyond_px)) {
            basins.AddWallGap(mine, root);
            door = true;
          }
        }
        if (!door) mine = basins.Union(mine, root);
      }
      lab[static_cast<size_t>(p)] = mine;
    };
    std::vector<int> queue;
    for (int l = levels; l >= 1; --l) {
      const int first = start[static_cast<size_t>(l)];
      const int last = first + level_count[static_cast<size_t>(l)];
      if (first == last) continue;
      auto spread = [&]() {
        for (size_t head = 0; head < queue.size(); ++head) {
          const int p = queue[head];
          assign(p);
          for (const int off : offsets) {
            const int q = p + off;
            if (lab[static_cast<size_t>(q)] == -1 && lv[q] == l) {
              lab[static_cast<size_t>(q)] = -2;
              queue.push_back(q);
            }
          }
        }
        queue.clear();
      };
      for (int i = first; i < last; ++i) {
        const int p = order[static_cast<size_t>(i)];
        if (lab[static_cast<size_t>(p - pcols)] >= 0 || lab[static_cast<size_t>(p - 1)] >= 0 ||
            lab[static_cast<size_t>(p + 1)] >= 0 || lab[static_cast<size_t>(p + pcols)] >= 0) {
          lab[static_cast<size_t>(p)] = -2;
          queue.push_back(p);
        }
      }
      spread();
      // What the flood did not reach starts new basins (local maxima of the clearance).
      for (int i = first; i < last; ++i) {
        const int p = order[static_cast<size_t>(i)];
        if (lab[static_cast<size_t>(p)] != -1) continue;
        lab[static_cast<size_t>(p)] = -2;
        queue.push_back(p);
        spread();
      }
    }
    order.clear();
    order.shrink_to_fit();
    level.release();

    // 7. Compact labels in row-major order of first pixel.
    std::vector<int> compact(basins.parent.size() + 1, 0);
    for (size_t b = 0; b < basins.parent.size(); ++b) {
      compact[b] = basins.Find(static_cast<int>(b));
    }
    std::vector<int> number(basins.parent.size() + 1, 0);
    int n = 0;
    for (int r = 0; r < rows; ++r) {
      int* out = labels->ptr<int>(r);
      const int* in = lab.data() + static_cast<size_t>(r + 1) * pcols + 1;
      for (int c = 0; c < cols; ++c) {
        if (in[c] < 0) continue;
        const size_t root = static_cast<size_t>(compact[static_cast<size_t>(in[c])]);
        if (number[root] == 0) number[root] = ++n;
        out[c] = number[root];
      }
    }
    return n;
  }
}

// Furniture against a wall (a desk, a shelf, a cabinet drawn solid or seen by the laser): the
// parts of the ink (`walls`, CV_8U 0/255) thicker than a wall - kept by an opening by a square
// two pixels wider than `wall_px` - less the wall behind them (opened pixels of a horizontal or
// vertical run of ink between two pixels of thin wall), whose pieces are at most `max_extent_px`
// long and touch the pixels of exactly one region in `labels` (CV_32S): their pixels take that
// region's label, so the room's area includes the furniture standing in it, as for free-standing
// furniture. A piece that touches two regions (a thick piece of wall between rooms, furniture
// against a slanted wall whose strip behind it was not told apart) is left as it is.
void LabelWallFurniture(const cv::Mat& walls, int wall_px, int max_extent_px, cv::Mat& labels) {
  const int rows = walls.rows;
  const int cols = walls.cols;
  const int k = std::max(3, wall_px + 2);
  cv::Mat thick = walls.clone();
  Open(thick, k);
  if (cv::countNonZero(thick) == 0) return;
  const cv::Mat thin = walls & ~thick;
  // The wall behind a piece: opened pixels of an ink run that has thin wall at both ends.
  cv::Mat behind(rows, cols, CV_8U, cv::Scalar(0));
  ForEachRowRun(walls, [&](int r, int c0, int c1) {
    const uint8_t* t = thin.ptr<uint8_t>(r);
    if (!t[c0] || !t[c1 - 1]) return;
    const uint8_t* o = thick.ptr<uint8_t>(r);
    uint8_t* b = behind.ptr<uint8_t>(r);
    for (int c = c0; c < c1; ++c) b[c] = o[c];
  });
  ForEachColumnRun(walls, [&](int c, int r0, int r1) {
    if (!thin.ptr<uint8_t>(r0)[c] || !thin.ptr<uint8_t>(r1 - 1)[c]) return;
    for (int r = r0; r < r1; ++r) behind.ptr<uint8_t>(r)[c] |= thick.ptr<uint8_t>(r)[c];
  });
  thick &= ~behind;
  cv::Mat lab;
  cv::Mat stats;
  cv::Mat centroids;
  const int n = cv::connectedComponentsWithStats(thick, lab, stats, centroids, 8, CV_32S);
  if (n <= 1) return;
  // The one region each piece touches (0: none yet, -1: more than one).
  std::vector<int> region(static_cast<size_t>(n), 0);
  for (int r = 0; r < rows; ++r) {
    const int* l = lab.ptr<int>(r);
    for (int c = 0; c < cols; ++c) {
      const int piece = l[c];
      if (piece == 0) continue;
      int& mine = region[static_cast<size_t>(piece)];
      const int nb[4][2] = {{r - 1, c}, {r + 1, c}, {r, c - 1}, {r, c + 1}};
      for (const auto& q : nb) {
        if (q[0] < 0 || q[1] < 0 || q[0] >= rows || q[1] >= cols) continue;
        const int other = labels.ptr<int>(q[0])[q[1]];
        if (other <= 0 || other == mine || mine < 0) continue;
        mine = mine == 0 ? other : -1;
      }
    }
  }
  for (int i = 1; i < n; ++i) {
    const bool small = stats.at<int>(i, cv::CC_STAT_WIDTH) <= max_extent_px &&
                       stats.at<int>(i, cv::CC_STAT_HEIGHT) <= max_extent_px;
    if (!small) region[static_cast<size_t>(i)] = 0;
  }
  for (int r = 0; r < rows; ++r) {
    const int* l = lab.ptr<int>(r);
    int* out = labels.ptr<int>(r);
    for (int c = 0; c < cols; ++c) {
      const int into = region[static_cast<size_t>(l[c])];
      if (l[c] != 0 && into > 0) out[c] = into;
    }
  }
}

}  // namespace

cv::Mat ExactDistance(const cv::Mat& mask) {
  SKETCHNAV_CHECK(mask.type() == CV_8U);
  const int rows = mask.rows;
  const int cols = mask.cols;
  // OpenCV's exact transform is faster; its float envelope is exact while squared column
  // indices fit a float mantissa (2^24 = 4096^2).
  if (cols <= 4096 && rows <= 4096) {
    cv::Mat dt;
    cv::distanceTransform(mask, dt, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
    return dt;
  }
  // Vertical distance to the nearest zero pixel in the column (rows sweeps, cache-friendly);
  // pixels with no zero in their column get a value larger than any in-image distance.
  const float inf = static_cast<float>(rows + cols) * static_cast<float>(rows + cols);
  cv::Mat g(rows, cols, CV_32F);
  for (int r = 0; r < rows; ++r) {
    const uint8_t* m = mask.ptr<uint8_t>(r);
    float* gr = g.ptr<float>(r);
    const float* up = r > 0 ? g.ptr<float>(r - 1) : nullptr;
    for (int c = 0; c < cols; ++c) gr[c] = m[c] == 0 ? 0.0f : (up ? up[c] + 1.0f : inf);
  }
  for (int r = rows - 2; r >= 0; --r) {
    float* gr = g.ptr<float>(r);
    const float* down = g.ptr<float>(r + 1);
    for (int c = 0; c < cols; ++c) gr[c] = std::min(gr[c], down[c] + 1.0f);
  }
  std::vector<double> f(static_cast<size_t>(cols));
  std::vector<double> z(static_cast<size_t>(cols) + 1);
  std::vector<int> v(static_cast<size_t>(cols));
  for (int r = 0; r < rows; ++r) {
    float* gr = g.ptr<float>(r);
    for (int c = 0; c < cols; ++c) {
      f[static_cast<size_t>(c)] = static_cast<double>(gr[c]) * gr[c];
    }
    EnvelopeRow(f.data(), gr, cols, v.data(), z.data());
  }
  return g;
}

cv::Mat BuildingFootprint(const cv::Mat& occupied, double gap_px) {
  const int rows = occupied.rows;
  const int cols = occupied.cols;
  if (!(gap_px > 0.0)) return cv::Mat(rows, cols, CV_8U, cv::Scalar(255));
  const double radius = 0.5 * gap_px;
  // Dilation: within `radius` of an occupied pixel; erosion of that: farther than `radius` from
  // every pixel the dilation left out.
  const cv::Mat dilated = ExactDistance(occupied == 0) <= radius;
  const cv::Mat closed = ExactDistance(dilated) > radius;
  // Holes filled: what a flood from beyond the image border through unclosed pixels misses.
  cv::Mat outside;
  cv::copyMakeBorder(closed, outside, 1, 1, 1, 1, cv::BORDER_CONSTANT, cv::Scalar(0));
  cv::floodFill(outside, cv::Point(0, 0), cv::Scalar(128), nullptr, cv::Scalar(0), cv::Scalar(0),
                4);
  return outside(cv::Rect(1, 1, cols, rows)) != 128;
}

Segmentation SegmentPlan(const cv::Mat& classes, const cv::Mat& lean_free, double res, bool drawing,
                         const RasterOptions& o) {
  SKETCHNAV_CHECK(classes.type() == CV_8U && res > 0.0);
  const int rows = classes.rows;
  const int cols = classes.cols;
  const double px_area = res * res;
  // Option lengths and areas in pixels, saturated just past the image.
  const int side_px = std::max(rows, cols) + 1;
  const std::int64_t area_px = static_cast<std::int64_t>(rows) * cols + 1;
  auto ceil_px = [&](double metres) { return PixelCount(std::ceil(metres / res), side_px); };
  auto ceil_area_px = [&](double m2) { return PixelCount(std::ceil(m2 / px_area), area_px); };
  Segmentation seg;

  cv::Mat ink = classes == kOccupied;
  cv::Mat unknown = classes == kUnknown;
  // 0. In an occupancy grid, occupied cells deeper than kMaxOccupiedDepthM from every free cell
  //    were never seen: an export that paints everything but free space black (walls, the outside
  //    and unexplored rooms alike) is read like a trinary map.
  if (!drawing) {
    const cv::Mat depth = ExactDistance(classes != kFree);
    const cv::Mat deep = ink & (depth > kMaxOccupiedDepthM / res);
    if (cv::countNonZero(deep) > 0) {
      ink.setTo(0, deep);
      unknown.setTo(255, deep);
    }
  }

  // 1. Small unknown pieces are anti-aliased ink edges or noise, not unexplored space: each pixel
  //    goes to the nearer of free and ink.
  if (cv::countNonZero(unknown) > 0) {
    cv::Mat small = unknown.clone();
    cv::Mat cleared(rows, cols, CV_8U, cv::Scalar(0));
    RemoveSmallComponents(small, ceil_area_px(o.min_region_area_m2), std::max(rows, cols) + 1,
                          &cleared);
    unknown = small;
    cleared.setTo(0, lean_free);
    ink |= cleared;
  }
  // 2. Specks and text: small ink components (small area and small extent) are dropped.
  // In an occupancy grid every occupied cell is something the laser hit: an obstacle, whatever
  // the segmentation makes of it (a speck is a table leg, a dashed run a wall). A grid without
  // unknown cells whose ink is a small share of the picture is a drawing served with a YAML
  // (white paper around the building; a SLAM export has unknown space, or paints it black):
  // its text, door swings and other thin curved lines are not obstacles.
  const cv::Mat seen = drawing ? cv::Mat() : ink.clone();
  const bool drawn_grid = !drawing && cv::countNonZero(unknown) == 0 &&
                          cv::countNonZero(ink) < kMaxDrawnInkShare * rows * cols;
  SetSmallComponents(ink, ceil_px(o.min_door_width_m), 8, false, ceil_area_px(o.max_speck_area_m2),
                     ink, 0);
  // Text in an occupancy grid (a drawing served with a map_server YAML) is kMinGridLetterHeightM
  // tall and more.
  const int min_letter_px = drawing ? 0 : std::max(4, ceil_px(kMinGridLetterHeightM));

  // 2b. Enclosed pockets of non-ink narrower than the narrowest door both ways (4-connected: the
  //     cells between hatch lines inside a wall's outline, counters of letters) are not space:
  //     they are filled, so hatched walls count as solid walls of their real thickness.
  const int door_px = ceil_px(o.min_door_width_m);
  // Solid as drawn, before the fill (pillars must be; a letter whose counter is filled is not).
  const cv::Mat unfilled = ink.clone();
  SetSmallComponents(~ink, door_px, 4, true, static_cast<int64_t>(door_px) * door_px, ink, 255);

  // 3. Thin drawing lines (door swings, leaves, furniture outlines) when walls are clearly thicker.
  seg.wall_thickness_px = MedianStrokeWidth(ink, ~(ink | unknown), ceil_px(kMaxWallThicknessM));
  // In a drawing a line is at least one pixel wide however coarse the plan (door swings and
  // furniture outlines are drawn one pixel thin at any scale); in an occupancy grid a pixel is a
  // measured cell, and a one-cell line coarser than max_line_width_m is a real thing.
  const int fine_px = PixelCount(std::floor(o.max_line_width_m / res + 1e-9), side_px);
  const int line_px = drawing && o.max_line_width_m > 0.0 ? std::max(1, fine_px) : fine_px;
  // The ink as drawn (before gaps are closed): measures how much of a closed shape is real ink.
  const cv::Mat drawn = ink.clone();
  // Walls one pixel thicker than lines are told apart in drawings only (their lines are drawn
  // with a pen; an occupancy grid's one-cell-thinner walls are noise, not lines).
  const bool closed = line_px >= 1 && seg.wall_thickness_px >= line_px + (drawing ? 1 : 2);
  if (closed) {
    // Close gaps narrower than a wall first (windows, hatching), so that walls stay whole.
    // Even-sized elements need the reflected anchor in the second step, else the result shifts
    // by a pixel (OpenCV's morphologyEx uses one anchor for both steps).
    const int t = seg.wall_thickness_px;
    // Free-standing drawings made of thin lines only (words, furniture outlines, symbols) go
    // first: closing would join a word that nearly spans its room to the walls on both sides.
    RemoveThinDrawings(ceil_px(o.max_clutter_size_m), line_px + 1, unfilled, ink);
    // Gaps narrower than a wall are closed in drawings and occupancy grids alike (in a grid: cells
    // of a wall the laser missed, between two runs of hits).
    Close(ink, t);
    if (t >= line_px + 2) {
      Open(ink, line_px + 1);
    } else {
      // Walls only one pixel thicker than lines: where a wall is a pixel thinner than its median
      // (a scanned or rasterised edge), the opening takes it with the lines. What it takes that is
      // a wall stroke (a straight one longer than any door leaf, or one made of horizontal and
      // vertical runs) comes back; swings are curved.
      const cv::Mat before = ink.clone();
      Open(ink, line_px + 1);
      RestoreWallStrokes(before, ceil_px(o.max_door_width_m), std::max(3, ceil_px(0.25)), ink);
    }
    // Closing fills the gaps of a wall; a solid it makes that is more than twice as thick as a
    // wall is a field of parallel thin lines (stair treads, hatched floor areas), i.e. a fill,
    // unless the lines were drawn that densely: where less than half of such a block is drawn
    // ink, it reverts to the drawn ink with thin lines removed.
    cv::Mat core;
    cv::erode(ink, core, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(2 * t + 1, 2 * t + 1)),
              cv::Point(-1, -1), 1, cv::BORDER_CONSTANT, cv::Scalar(0));
    if (cv::countNonZero(core) > 0) {
      cv::Mat block;
      cv::dilate(core, block,
                 cv::getStructuringElement(cv::MORPH_RECT, cv::Size(2 * t + 1, 2 * t + 1)));
      block &= ink;
      SKETCHNAV_CHECK(core.isContinuous() && block.isContinuous() && drawn.isContinuous() &&
                      ink.isContinuous());
      const uint8_t* cp = core.ptr<uint8_t>(0);
      const uint8_t* bp = block.ptr<uint8_t>(0);
      const uint8_t* dp = drawn.ptr<uint8_t>(0);
      uint8_t* ip = ink.ptr<uint8_t>(0);
      cv::Mat thin_removed;  // the drawn ink without thin lines, made when first needed
      std::vector<int> comp;
      const int npx = rows * cols;
      for (int i = 0; i < npx; ++i) {
        if (!cp[i] || !bp[i]) continue;  // not a core pixel, or its block is done
        TakeComponent(block, i, 8, &comp);
        int64_t drawn_px = 0;
        for (const int p : comp) drawn_px += dp[p] ? 1 : 0;
        if (2 * drawn_px >= static_cast<int64_t>(comp.size())) continue;
        if (thin_removed.empty()) {
          thin_removed = drawn.clone();
          Open(thin_removed, line_px + 1);
        }
        const uint8_t* tp = thin_removed.ptr<uint8_t>(0);
        for (const int p : comp) ip[p] = tp[p];
      }
    }
    // Ink is never created where the plan is unknown.
    ink.setTo(0, unknown);
  }

  // 4. Free-standing clutter (not part of the wall network, small, not wall-like) is filled for
  //    the segmentation; solid compact pieces are pillars (holes in the result). Rows of
  //    letter-sized pieces are text, never pillars or walls.
  cv::Mat clutter(rows, cols, CV_8U, cv::Scalar(0));
  cv::Mat pillars(rows, cols, CV_8U, cv::Scalar(0));
  cv::Mat furniture(rows, cols, CV_8U, cv::Scalar(0));
  {
    std::vector<std::vector<cv::Point>> contours;
    std::vector<cv::Vec4i> hierarchy;
    cv::findContours(ink, contours, hierarchy, cv::RETR_CCOMP, cv::CHAIN_APPROX_SIMPLE);
    const double max_clutter_px = o.max_clutter_size_m / res;
    const double max_pillar_px = o.max_pillar_size_m / res;
    const double letter_px = o.min_door_width_m / res;
    struct Piece {
      size_t contour;
      cv::Rect box;
      bool text = false;
    };
    std::vector<Piece> pieces;
    for (size_t i = 0; i < contours.size(); ++i) {
      if (hierarchy[i][3] >= 0) continue;  // a hole boundary
      const cv::Rect box = cv::boundingRect(contours[i]);
      if (box.x == 0 || box.y == 0 || box.x + box.width == cols || box.y + box.height == rows) {
        continue;
      }
      // Longer pieces are walls: drawings (a word, a group of furniture) are at most a few
      // clutter sizes long, and without closing every piece is drawn solid.
      const int extent = std::max(box.width, box.height);
      if (extent > (closed ? 4.0 : 1.0) * max_clutter_px) continue;
      pieces.push_back({i, box});
    }
    {
      std::vector<cv::Rect> boxes;
      for (const Piece& piece : pieces) boxes.push_back(piece.box);
      const std::vector<bool> text = TextBoxes(boxes, letter_px, min_letter_px);
      for (size_t i = 0; i < pieces.size(); ++i) pieces[i].text = text[i];
    }
    for (const Piece& piece : pieces) {
      const std::vector<cv::Point>& contour = contours[piece.contour];
      const cv::Rect& box = piece.box;
      const int extent = std::max(box.width, box.height);
      // Area enclosed by the outer boundary, in pixels (the contour runs through pixel centres).
      const double filled = cv::contourArea(contour) + 0.5 * cv::arcLength(contour, true) + 1.0;
      const double elongation = (static_cast<double>(box.width) * box.width +
                                 static_cast<double>(box.height) * box.height) /
                                filled;
      cv::Mat fill_roi(box.height, box.width, CV_8U, cv::Scalar(0));
      cv::drawContours(fill_roi, contours, static_cast<int>(piece.contour), cv::Scalar(255),
                       cv::FILLED, cv::LINE_8, cv::noArray(), 0, cv::Point(-box.x, -box.y));
      // A wall piece is drawn solid: a piece that closing made mostly of gaps (a word, furniture
      // outlines run together) is a drawing, whatever its shape and size.
      const cv::Mat piece_ink = ink(box) & fill_roi;
      const bool solid_drawn =
          4 * cv::countNonZero(drawn(box) & piece_ink) >= 3 * cv::countNonZero(piece_ink);
      // A word (drawings only) whose letters touch is one piece, elongated like a wall, but its ink
      // fills less than half of its smallest enclosing rectangle, which is narrower than a letter
      // is tall (a piece of wall, even a diagonal one, fills its rectangle).
      bool word = false;
      if (drawing && !piece.text && extent <= max_clutter_px) {
        const cv::RotatedRect rect = cv::minAreaRect(contour);
        const double short_side = std::min(rect.size.width, rect.size.height) + 1.0;
        const double rect_area = (rect.size.width + 1.0) * (rect.size.height + 1.0);
        word = short_side < letter_px && 2.0 * cv::countNonZero(piece_ink) < rect_area;
      }
      if (!piece.text && !word && solid_drawn &&
          (extent > max_clutter_px || elongation >= o.min_wall_elongation)) {
        continue;
      }
      // Solid furniture is an obstacle; text and drawings made of lines are not.
      if (!piece.text && !word && solid_drawn) furniture(box) |= piece_ink;
      // Beyond clutter size only the drawing's own ink is cleared, not what it encloses.
      clutter(box) |= extent > max_clutter_px ? piece_ink : fill_roi;
      if (!piece.text && !word && extent <= max_pillar_px && elongation <= 2.6) {
        // Drawn solid, not made solid by closing or filling (a letter is not a pillar).
        const double ink_px = cv::countNonZero(unfilled(box) & fill_roi);
        if (ink_px >= 0.9 * cv::countNonZero(fill_roi)) pillars(box) |= piece_ink;
      }
    }
  }
  ink.setTo(0, clutter);
  seg.walls = ink;
  if (drawing) {
    seg.obstacles = ink | pillars | furniture;
  } else if (drawn_grid) {
    seg.obstacles = GridObstacles(seen, line_px, o.min_door_width_m / res, min_letter_px,
                                  ceil_area_px(o.max_speck_area_m2), std::max(3, ceil_px(0.25)),
                                  std::max(3, ceil_px(0.25)));
  } else {
    seg.obstacles = seen;
  }

  // 5. The free space to segment: neither ink nor unknown (clutter counts as free).
  cv::Mat domain = ~(ink | unknown);
  domain.setTo(255, clutter);
  // The building's outline, in an occupancy grid: every occupied cell is something the laser hit,
  // and unknown space bounds what it saw. A drawing's outside is the paper around the building,
  // which reaches the image border. Pieces found to reach the image border leave the footprint
  // below.
  seg.footprint = BuildingFootprint(classes != kFree, drawing ? 0.0 : o.max_facade_gap_m / res);
  domain &= seg.footprint;
  const int factor =
      std::max(1, PixelCount(std::floor(o.segmentation_resolution_m / res + 1e-9), side_px));
  if (factor >= 2) {
    // Segment on a grid `factor` times coarser (a cell is free when all its pixels are), then
    // give each pixel its cell's label and grow the labels over the remaining free pixels.
    const int crows = (rows + factor - 1) / factor;
    const int ccols = (cols + factor - 1) / factor;
    cv::Mat padded(crows * factor, ccols * factor, CV_8U, cv::Scalar(0));
    domain.copyTo(padded(cv::Rect(0, 0, cols, rows)));
    cv::Mat coarse;
    cv::erode(padded, padded, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(factor, factor)),
              cv::Point(0, 0), 1, cv::BORDER_CONSTANT, cv::Scalar(0));
    cv::resize(padded, coarse, cv::Size(ccols, crows), 0, 0, cv::INTER_NEAREST);
    padded.release();
    cv::Mat coarse_labels;
    FloodDomain(coarse, res * factor, 0.5 - 0.5 / factor, o, &coarse_labels);
    seg.labels = cv::Mat(rows, cols, CV_32S, cv::Scalar(0));
    std::vector<int> queue;
    for (int r = 0; r < rows; ++r) {
      const int* cl = coarse_labels.ptr<int>(r / factor);
      const uint8_t* dm = domain.ptr<uint8_t>(r);
      int* out = seg.labels.ptr<int>(r);
      for (int c = 0; c < cols; ++c) {
        if (dm[c]) out[c] = cl[c / factor];
      }
    }
    // Breadth-first growth over free pixels without a label, from the labelled ones (raster
    // order seeds: deterministic).
    int* lp = seg.labels.ptr<int>(0);
    const uint8_t* dp = domain.ptr<uint8_t>(0);
    SKETCHNAV_CHECK(seg.labels.isContinuous() && domain.isContinuous());
    for (int r = 0; r < rows; ++r) {
      for (int c = 0; c < cols; ++c) {
        const int i = r * cols + c;
        if (lp[i] == 0) continue;
        if ((c > 0 && dp[i - 1] && !lp[i - 1]) || (c + 1 < cols && dp[i + 1] && !lp[i + 1]) ||
            (r > 0 && dp[i - cols] && !lp[i - cols]) ||
            (r + 1 < rows && dp[i + cols] && !lp[i + cols])) {
          queue.push_back(i);
        }
      }
    }
    for (size_t head = 0; head < queue.size(); ++head) {
      const int i = queue[head];
      const int r = i / cols;
      const int c = i % cols;
      const int nb[4] = {c > 0 ? i - 1 : -1, c + 1 < cols ? i + 1 : -1, r > 0 ? i - cols : -1,
                         r + 1 < rows ? i + cols : -1};
      for (const int q : nb) {
        if (q >= 0 && dp[q] && !lp[q]) {
          lp[q] = lp[i];
          queue.push_back(q);
        }
      }
    }
    // Renumber by first pixel in row-major order.
    double max_label = 0.0;
    cv::minMaxLoc(coarse_labels, nullptr, &max_label);
    std::vector<int> number(static_cast<size_t>(max_label) + 1, 0);
    int n = 0;
    const size_t npx = static_cast<size_t>(rows) * static_cast<size_t>(cols);
    for (size_t i = 0; i < npx; ++i) {
      if (lp[i] == 0) continue;
      int& id = number[static_cast<size_t>(lp[i])];
      if (id == 0) id = ++n;
      lp[i] = id;
    }
    seg.region_count = n;
  } else {
    seg.region_count = FloodDomain(domain, res, 0.0, o, &seg.labels);
  }

  // 8. Areas, border contact and shared boundary lengths of the pieces.
  const int n = seg.region_count;
  std::vector<int64_t> area(static_cast<size_t>(n) + 1, 0);
  std::vector<uint8_t> outside(static_cast<size_t>(n) + 1, 0);
  std::vector<std::map<int, int64_t>> adj(static_cast<size_t>(n) + 1);
  for (int r = 0; r < rows; ++r) {
    const int* l = seg.labels.ptr<int>(r);
    const int* below = r + 1 < rows ? seg.labels.ptr<int>(r + 1) : nullptr;
    for (int c = 0; c < cols; ++c) {
      const int a = l[c];
      if (a == 0) continue;
      ++area[static_cast<size_t>(a)];
      if (r == 0 || c == 0 || r + 1 == rows || c + 1 == cols) outside[static_cast<size_t>(a)] = 1;
      if (c + 1 < cols && l[c + 1] != 0 && l[c + 1] != a) {
        ++adj[static_cast<size_t>(a)][l[c + 1]];
        ++adj[static_cast<size_t>(l[c + 1])][a];
      }
      if (below && below[c] != 0 && below[c] != a) {
        ++adj[static_cast<size_t>(a)][below[c]];
        ++adj[static_cast<size_t>(below[c])][a];
      }
    }
  }
  // 9. Small pieces merge into the neighbour they share most boundary with (smallest first);
  //    without a neighbour they vanish.
  std::vector<int> target(static_cast<size_t>(n) + 1);
  std::iota(target.begin(), target.end(), 0);
  std::vector<uint8_t> dropped(static_cast<size_t>(n) + 1, 0);
  const int64_t min_area_px = ceil_area_px(o.min_region_area_m2);
  // Min-heap of (area, id): areas only grow, so an entry whose area is stale is pushed again.
  std::priority_queue<std::pair<int64_t, int>, std::vector<std::pair<int64_t, int>>, std::greater<>>
      small;
  for (int k = 1; k <= n; ++k) {
    if (!outside[static_cast<size_t>(k)] && area[static_cast<size_t>(k)] < min_area_px) {
      small.emplace(area[static_cast<size_t>(k)], k);
    }
  }
  while (!small.empty()) {
    const auto [queued_area, best] = small.top();
    small.pop();
    if (target[static_cast<size_t>(best)] != best || dropped[static_cast<size_t>(best)] ||
        outside[static_cast<size_t>(best)] || area[static_cast<size_t>(best)] >= min_area_px) {
      continue;
    }
    if (queued_area != area[static_cast<size_t>(best)]) {
      small.emplace(area[static_cast<size_t>(best)], best);
      continue;
    }
    int into = -1;
    int64_t shared = 0;
    for (const auto& [other, len] : adj[static_cast<size_t>(best)]) {
      if (len > shared) {
        shared = len;
        into = other;
      }
    }
    if (into < 0) {
      dropped[static_cast<size_t>(best)] = 1;
      continue;
    }
    target[static_cast<size_t>(best)] = into;
    area[static_cast<size_t>(into)] += area[static_cast<size_t>(best)];
    outside[static_cast<size_t>(into)] |= outside[static_cast<size_t>(best)];
    for (const auto& [other, len] : adj[static_cast<size_t>(best)]) {
      if (other == into) continue;
      adj[static_cast<size_t>(into)][other] += len;
      auto& back = adj[static_cast<size_t>(other)];
      back.erase(best);
      back[into] += len;
    }
    adj[static_cast<size_t>(into)].erase(best);
    adj[static_cast<size_t>(best)].clear();
  }
  auto resolve = [&](int k) {
    int root = k;
    while (target[static_cast<size_t>(root)] != root) root = target[static_cast<size_t>(root)];
    while (target[static_cast<size_t>(k)] != root) {  // path compression
      const int next = target[static_cast<size_t>(k)];
      target[static_cast<size_t>(k)] = root;
      k = next;
    }
    return root;
  };
  const size_t npx = static_cast<size_t>(rows) * static_cast<size_t>(cols);
  std::vector<int> final_id(static_cast<size_t>(n) + 1, 0);
  int count = 0;
  std::vector<int> new_of_root(static_cast<size_t>(n) + 1, 0);
  int* lp = seg.labels.ptr<int>(0);
  const uint8_t* pil = pillars.ptr<uint8_t>(0);
  uint8_t* fp = seg.footprint.ptr<uint8_t>(0);
  SKETCHNAV_CHECK(pillars.isContinuous() && seg.labels.isContinuous() &&
                  seg.footprint.isContinuous());
  for (int k = 1; k <= n; ++k) final_id[static_cast<size_t>(k)] = resolve(k);
  for (size_t i = 0; i < npx; ++i) {
    if (lp[i] == 0) continue;
    const int root = final_id[static_cast<size_t>(lp[i])];
    if (outside[static_cast<size_t>(root)] || dropped[static_cast<size_t>(root)] || pil[i]) {
      // Free space that reaches the image border is outside the building too.
      if (outside[static_cast<size_t>(root)]) fp[i] = 0;
      lp[i] = 0;
      continue;
    }
    if (new_of_root[static_cast<size_t>(root)] == 0)
      new_of_root[static_cast<size_t>(root)] = ++count;
    lp[i] = new_of_root[static_cast<size_t>(root)];
  }
  seg.region_count = count;
  // 10. Furniture against the walls belongs to the room it stands in.
  if (count > 0) {
    LabelWallFurniture(seg.walls, seg.wall_thickness_px, ceil_px(o.max_clutter_size_m), seg.labels);
  }
  return seg;
}

}  // namespace sketchnav::sketch::raster

// DXF reading: our own structural check of the text (dxflib accepts anything), dxflib parsing into
// raw entities and block definitions, then block expansion with transforms and arc flattening.

#include "dxf_read.hpp"

#include <dxflib/dl_creationadapter.h>
#include <dxflib/dl_dxf.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <utility>

namespace sketchnav::sketch::dxf {
namespace {

using core::Vec2;

constexpr double kPi = 3.14159265358979323846;
constexpr size_t kMaxLine = 1023;   // dxflib reads lines into 1024-byte buffers.
constexpr int kMaxBlockDepth = 64;  // Nesting deeper than this is refused.

std::string Upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

std::string Trim(const std::string& s) {
  size_t b = 0;
  size_t e = s.size();
  while (b < e && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1]))) --e;
  return s.substr(b, e - b);
}

// A short printable rendering of a value for messages.
std::string Quote(const std::string& s) {
  std::string out;
  for (char c : s.substr(0, 24)) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u >= 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof(buf), "\\x%02x", u);
      out += buf;
    } else {
      out += c;
    }
  }
  if (s.size() > 24) out += "...";
  return "\"" + out + "\"";
}

std::string FormatNumber(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%g", v);
  return buf;
}

bool IsRealCode(int code) {
  return (code >= 10 && code <= 59) || (code >= 110 && code <= 149) ||
         (code >= 210 && code <= 239) || (code >= 460 && code <= 469) ||
         (code >= 1010 && code <= 1059);
}
// Codes whose magnitude is bounded by max_abs_coordinate: points, radii, heights, scales.
bool IsBoundedCode(int code) { return (code >= 10 && code <= 49) || (code >= 110 && code <= 149); }

bool ParseInt(const std::string& s, long* out) {
  if (s.empty()) return false;
  errno = 0;
  char* end = nullptr;
  const long v = std::strtol(s.c_str(), &end, 10);
  if (errno != 0 || end == s.c_str() || *end != '\0') return false;
  *out = v;
  return true;
}

bool ParseReal(const std::string& s, double* out) {
  if (s.empty()) return false;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (end == s.c_str() || *end != '\0') return false;
  *out = v;
  return true;
}

// --- Structural check ------------------------------------------------------------------------

struct EntityCheck {
  std::string type;
  std::string layer = "0";
  int line = 0;
  int vertices = 0;     // code-10 groups
  int groups = 0;       // all groups
  long declared = -1;   // LWPOLYLINE code 90
  long max_count = 0;   // SPLINE 72/73/74, LEADER 76: allocation sizes dxflib trusts
  std::string problem;  // first problem, reported when the layer is known
  int problem_line = 0;
};

core::Status FinishEntity(const EntityCheck& e) {
  const std::string what = e.type + " on layer " + e.layer;
  if (!e.problem.empty()) {
    return core::BadInput(what + ": " + e.problem).WithFile("", e.problem_line);
  }
  if (e.type == "LWPOLYLINE" && e.declared >= 0 && e.declared != e.vertices) {
    return core::BadInput(what + ": vertex count (group code 90) is " +
                          std::to_string(e.declared) + " but it has " +
                          std::to_string(e.vertices) + " vertices")
        .WithFile("", e.line);
  }
  if (e.max_count > e.groups) {
    return core::BadInput(what + ": declares " + std::to_string(e.max_count) +
                          " points but has only " + std::to_string(e.groups) + " values")
        .WithFile("", e.line);
  }
  return core::Status::Ok();
}

}  // namespace

core::Status CheckDxfText(const std::string& bytes, const ReadOptions& options) {
  if (bytes.empty()) return core::BadInput("not a DXF file: it is empty");
  if (bytes.compare(0, 18, "AutoCAD Binary DXF") == 0) {
    return core::BadInput("binary DXF is not supported: save the drawing as ASCII DXF");
  }
  // Common files renamed .dxf get a name rather than a byte offset.
  const std::pair<const char*, const char*> magics[] = {
      {"\x89PNG", "a PNG image"}, {"\xFF\xD8\xFF", "a JPEG image"}, {"%PDF", "a PDF document"},
      {"PK\x03\x04", "a ZIP archive (DWG, DXZ or office file?)"}, {"\x1F\x8B", "gzip data"},
      {"AC10", "a DWG drawing (export it as DXF)"}};
  for (const auto& [magic, what] : magics) {
    if (bytes.compare(0, std::char_traits<char>::length(magic), magic) == 0) {
      return core::BadInput(std::string("not a DXF file: it is ") + what);
    }
  }
  for (size_t i = 0; i < bytes.size(); ++i) {
    const auto c = static_cast<unsigned char>(bytes[i]);
    if (c < 0x20 && c != '\n' && c != '\r' && c != '\t') {
      return core::BadInput("not a DXF file: it contains binary data (byte " + std::to_string(i) +
                            " is 0x" + [c] {
                              char buf[4];
                              std::snprintf(buf, sizeof(buf), "%02x", c);
                              return std::string(buf);
                            }() + ")");
    }
  }
  // Lines, without the line break (and a UTF-8 byte order mark at the start).
  std::vector<std::pair<size_t, size_t>> lines;  // [begin, end)
  size_t pos = bytes.compare(0, 3, "\xEF\xBB\xBF") == 0 ? 3 : 0;
  while (pos < bytes.size()) {
    size_t nl = bytes.find('\n', pos);
    if (nl == std::string::npos) nl = bytes.size();
    size_t end = nl;
    if (end > pos && bytes[end - 1] == '\r') --end;
    if (end - pos > kMaxLine) {
      return core::BadInput("line is " + std::to_string(end - pos) + " characters long; DXF lines " +
                            "are at most " + std::to_string(kMaxLine))
          .WithFile("", static_cast<int>(lines.size() + 1));
    }
    lines.emplace_back(pos, end);
    pos = nl + 1;
  }
  auto line_text = [&](size_t i) {
    return bytes.substr(lines[i].first, lines[i].second - lines[i].first);
  };
  size_t i = 0;
  while (i < lines.size() && Trim(line_text(i)).empty()) ++i;  // leading blank lines
  // Leading 999 comments are allowed; then the first group must be 0 / SECTION.
  while (i + 1 < lines.size() && Trim(line_text(i)) == "999") i += 2;
  if (i + 1 >= lines.size() || Trim(line_text(i)) != "0" || Trim(line_text(i + 1)) != "SECTION") {
    return core::BadInput("not a DXF file: it does not start with group code 0 / SECTION");
  }
  std::string section;
  bool expect_section_name = false;
  bool in_entity = false;
  EntityCheck entity;
  int64_t entity_count = 0;
  for (; i < lines.size(); i += 2) {
    const int line_no = static_cast<int>(i + 1);
    const std::string code_text = Trim(line_text(i));
    if (code_text.empty() && i + 1 >= lines.size()) break;  // trailing blank line
    long code = 0;
    if (!ParseInt(code_text, &code)) {
      return core::BadInput("not a DXF file: expected a group code (an integer), found " +
                            Quote(code_text))
          .WithFile("", line_no);
    }
    if (i + 1 >= lines.size()) {
      return core::BadInput("truncated: group code " + std::to_string(code) + " has no value")
          .WithFile("", line_no);
    }
    const std::string raw_value = line_text(i + 1);
    const std::string value = Trim(raw_value);
    if (code == 0) {
      if (in_entity) SKETCHNAV_RETURN_IF_ERROR(FinishEntity(entity));
      in_entity = false;
      if (value == "SECTION") {
        expect_section_name = true;
      } else if (value == "ENDSEC") {
        section.clear();
      } else if (value == "EOF") {
        break;
      } else if (section == "ENTITIES" || section == "BLOCKS") {
        if (++entity_count > options.max_entities) {
          return core::BadInput("too many entities: more than " +
                                std::to_string(options.max_entities) + " (max_entities)");
        }
        in_entity = true;
        entity = EntityCheck();
        entity.type = value;
        entity.line = line_no;
      }
      continue;
    }
    if (code == 2 && expect_section_name) {
      section = value;
      expect_section_name = false;
      continue;
    }
    if (!in_entity) continue;
    ++entity.groups;
    if (code == 8) entity.layer = value;
    if (code == 10) ++entity.vertices;
    if (entity.type == "LWPOLYLINE" && code == 90) {
      if (!ParseInt(value, &entity.declared) || entity.declared < 0) {
        entity.declared = -1;
        if (entity.problem.empty()) {
          entity.problem = "vertex count (group code 90) " + Quote(value) + " is not a count";
          entity.problem_line = line_no + 1;
        }
      }
    }
    if (((entity.type == "SPLINE" && code >= 72 && code <= 74) ||
         (entity.type == "LEADER" && code == 76))) {
      long n = 0;
      if (ParseInt(value, &n)) entity.max_count = std::max(entity.max_count, n);
    }
    if (IsRealCode(static_cast<int>(code)) && entity.problem.empty()) {
      double v = 0.0;
      const bool is_coordinate = code >= 10 && code <= 39;
      const std::string name = std::string(is_coordinate ? "coordinate" : "value") +
                               " (group code " + std::to_string(code) + ")";
      if (!ParseReal(value, &v)) {
        entity.problem = name + " " + Quote(value) + " is not a number";
      } else if (!std::isfinite(v) || std::fabs(v) > 1e300) {
        entity.problem = name + " is " + value + ", not a finite number";
      } else if (IsBoundedCode(static_cast<int>(code)) &&
                 std::fabs(v) > options.max_abs_coordinate) {
        entity.problem = name + " is " + value + ", beyond the limit of " +
                         FormatNumber(options.max_abs_coordinate) +
                         " drawing units (max_abs_coordinate)";
      }
      if (!entity.problem.empty()) entity.problem_line = line_no + 1;
    }
  }
  if (in_entity) SKETCHNAV_RETURN_IF_ERROR(FinishEntity(entity));
  return core::Status::Ok();
}

double InsunitsToMetres(int code) {
  switch (code) {
    case 1: return 0.0254;
    case 2: return 0.3048;
    case 3: return 1609.344;
    case 4: return 0.001;
    case 5: return 0.01;
    case 6: return 1.0;
    case 7: return 1000.0;
    case 8: return 0.0254e-6;
    case 9: return 0.0254e-3;
    case 10: return 0.9144;
    case 11: return 1e-10;
    case 12: return 1e-9;
    case 13: return 1e-6;
    case 14: return 0.1;
    case 15: return 10.0;
    case 16: return 100.0;
    case 17: return 1e9;
    case 18: return 1.495978707e11;
    case 19: return 9.4607304725808e15;
    case 20: return 3.0856776e16;
    case 21: return 1200.0 / 3937.0;
    case 22: return 100.0 / 3937.0;
    case 23: return 3600.0 / 3937.0;
    case 24: return 6336000.0 / 3937.0;
    default: return 0.0;
  }
}

// --- Curves ----------------------------------------------------------------------------------

namespace {

// Point of the (rational) B-spline at parameter t by de Boor's algorithm, in homogeneous
// coordinates (w x, w y, w) so that weights need no special case.
Vec2 DeBoor(int p, const std::vector<double>& knots, const std::vector<Vec2>& control,
            const std::vector<double>& weights, double t) {
  const int n = static_cast<int>(control.size());
  int s = p;
  while (s < n - 1 && knots[static_cast<size_t>(s) + 1] <= t) ++s;
  std::vector<Eigen::Vector3d> d(static_cast<size_t>(p) + 1);
  for (int j = 0; j <= p; ++j) {
    const size_t i = static_cast<size_t>(j + s - p);
    d[static_cast<size_t>(j)] = Eigen::Vector3d(weights[i] * control[i].x(),
                                                weights[i] * control[i].y(), weights[i]);
  }
  for (int r = 1; r <= p; ++r) {
    for (int j = p; j >= r; --j) {
      const size_t i = static_cast<size_t>(j + s - p);
      const double den = knots[i + static_cast<size_t>(p + 1 - r)] - knots[i];
      const double alpha = den > 0.0 ? (t - knots[i]) / den : 0.0;
      d[static_cast<size_t>(j)] =
          (1.0 - alpha) * d[static_cast<size_t>(j) - 1] + alpha * d[static_cast<size_t>(j)];
    }
  }
  const Eigen::Vector3d& h = d[static_cast<size_t>(p)];
  return h.z() != 0.0 ? Vec2(h.x() / h.z(), h.y() / h.z()) : Vec2(h.x(), h.y());
}

constexpr int kMaxCurveDepth = 10;  // each initial piece splits into at most 1024 chords

template <typename Eval>
void Refine(const Eval& eval, double t0, const Vec2& p0, double t1, const Vec2& p1, double tol,
            int depth, std::vector<Vec2>* out) {
  const double tm = 0.5 * (t0 + t1);
  const Vec2 pm = eval(tm);
  if (depth < kMaxCurveDepth && core::PointSegmentDistance(pm, p0, p1) > tol) {
    Refine(eval, t0, p0, tm, pm, tol, depth + 1, out);
    Refine(eval, tm, pm, t1, p1, tol, depth + 1, out);
  } else {
    out->push_back(p1);
  }
}

}  // namespace

std::vector<Vec2> FlattenBSpline(int degree, std::vector<double> knots,
                                 const std::vector<Vec2>& control, std::vector<double> weights,
                                 double tol) {
  const int n = static_cast<int>(control.size());
  if (n < 2) return control;
  const int p = std::clamp(degree, 1, n - 1);
  bool rational = weights.size() == control.size();
  for (double w : weights) rational = rational && w > 0.0 && std::isfinite(w);
  if (!rational) weights.assign(control.size(), 1.0);
  const size_t m = static_cast<size_t>(n + p + 1);
  bool knots_ok = knots.size() == m && knots[static_cast<size_t>(n)] > knots[static_cast<size_t>(p)];
  for (size_t i = 1; i < knots.size() && knots_ok; ++i) knots_ok = knots[i] >= knots[i - 1];
  if (!knots_ok) {  // clamped uniform knots, as CAD programs write by default
    knots.assign(m, 0.0);
    for (size_t i = 0; i < m; ++i) {
      const double k = static_cast<double>(static_cast<int>(i) - p) / (n - p);
      knots[i] = std::clamp(k, 0.0, 1.0);
    }
  }
  auto eval = [&](double t) { return DeBoor(p, knots, control, weights, t); };
  std::vector<Vec2> out;
  const double t_begin = knots[static_cast<size_t>(p)];
  out.push_back(eval(t_begin));
  const double tol_pos = tol > 0.0 ? tol : 1e-9;
  for (int s = p; s < n; ++s) {
    const double a = knots[static_cast<size_t>(s)];
    const double b = knots[static_cast<size_t>(s) + 1];
    if (!(b > a)) continue;
    // Four pieces per knot span before refinement, so an S-bend inside a span is not missed.
    for (int k = 0; k < 4; ++k) {
      const double t0 = a + (b - a) * k / 4.0;
      const double t1 = k == 3 ? b : a + (b - a) * (k + 1) / 4.0;
      // The end of the last span is evaluated from the left (the span search stops at n - 1).
      Refine(eval, t0, out.back(), t1, eval(t1), tol_pos, 0, &out);
    }
  }
  return out;
}

std::vector<Vec2> FlattenFitPoints(const std::vector<Vec2>& fit) {
  std::vector<Vec2> pts;
  for (const Vec2& q : fit) {
    if (pts.empty() || (q - pts.back()).norm() > 0.0) pts.push_back(q);
  }
  const size_t n = pts.size();
  if (n < 3) return pts;
  // Chord-length parameters; tangents by central differences (one-sided at the ends).
  std::vector<double> t(n, 0.0);
  for (size_t i = 1; i < n; ++i) t[i] = t[i - 1] + (pts[i] - pts[i - 1]).norm();
  std::vector<Vec2> m(n);
  m[0] = (pts[1] - pts[0]) / (t[1] - t[0]);
  m[n - 1] = (pts[n - 1] - pts[n - 2]) / (t[n - 1] - t[n - 2]);
  for (size_t i = 1; i + 1 < n; ++i) m[i] = (pts[i + 1] - pts[i - 1]) / (t[i + 1] - t[i - 1]);
  std::vector<Vec2> out = {pts[0]};
  constexpr int kSteps = 8;
  for (size_t i = 0; i + 1 < n; ++i) {
    const double h = t[i + 1] - t[i];
    for (int k = 1; k <= kSteps; ++k) {
      const double u = static_cast<double>(k) / kSteps;
      const double h00 = 2 * u * u * u - 3 * u * u + 1, h10 = u * u * u - 2 * u * u + u;
      const double h01 = -2 * u * u * u + 3 * u * u, h11 = u * u * u - u * u;
      out.push_back(h00 * pts[i] + h10 * h * m[i] + h01 * pts[i + 1] + h11 * h * m[i + 1]);
    }
  }
  return out;
}

// --- Text ------------------------------------------------------------------------------------

namespace {

void AppendUtf8(uint32_t cp, std::string* out) {
  if (cp < 0x80) {
    out->push_back(static_cast<char>(cp));
  } else if (cp < 0x800) {
    out->push_back(static_cast<char>(0xC0 | (cp >> 6)));
    out->push_back(static_cast<char>(0x80 | (cp & 0x3F)));
  } else if (cp < 0x10000) {
    out->push_back(static_cast<char>(0xE0 | (cp >> 12)));
    out->push_back(static_cast<char>(0x80 | ((cp >> 6) & 0x3F)));
    out->push_back(static_cast<char>(0x80 | (cp & 0x3F)));
  } else if (cp < 0x110000) {
    out->push_back(static_cast<char>(0xF0 | (cp >> 18)));
    out->push_back(static_cast<char>(0x80 | ((cp >> 12) & 0x3F)));
    out->push_back(static_cast<char>(0x80 | ((cp >> 6) & 0x3F)));
    out->push_back(static_cast<char>(0x80 | (cp & 0x3F)));
  }
}

std::string CollapseSpaces(const std::string& s) {
  std::string out;
  bool space = false;
  for (char c : s) {
    if (std::isspace(static_cast<unsigned char>(c))) {
      space = true;
      continue;
    }
    if (space && !out.empty()) out.push_back(' ');
    space = false;
    out.push_back(c);
  }
  return out;
}

}  // namespace

std::string ToUtf8(const std::string& s) {
  bool valid = true;
  for (size_t i = 0; i < s.size() && valid;) {
    const auto c = static_cast<unsigned char>(s[i]);
    size_t n = 0;
    if (c < 0x80) {
      n = 0;
    } else if ((c & 0xE0) == 0xC0 && c >= 0xC2) {
      n = 1;
    } else if ((c & 0xF0) == 0xE0) {
      n = 2;
    } else if ((c & 0xF8) == 0xF0 && c <= 0xF4) {
      n = 3;
    } else {
      valid = false;
      break;
    }
    if (i + n >= s.size()) {
      valid = false;
      break;
    }
    for (size_t k = 1; k <= n; ++k) {
      if ((static_cast<unsigned char>(s[i + k]) & 0xC0) != 0x80) valid = false;
    }
    i += n + 1;
  }
  if (valid) return s;
  std::string out;
  for (char c : s) AppendUtf8(static_cast<unsigned char>(c), &out);
  return out;
}

std::string StripMText(const std::string& raw) {
  std::string out;
  const size_t n = raw.size();
  size_t i = 0;
  while (i < n) {
    const char c = raw[i];
    if (c == '{' || c == '}') {
      ++i;
      continue;
    }
    if (c != '\\' || i + 1 >= n) {
      out.push_back(c);
      ++i;
      continue;
    }
    const char k = raw[i + 1];
    switch (k) {
      case 'P':
      case 'p':
      case '~':
      case 'X':
        out.push_back(' ');
        i += 2;
        break;
      case '\\':
      case '{':
      case '}':
        out.push_back(k);
        i += 2;
        break;
      case 'L': case 'l': case 'O': case 'o': case 'K': case 'k': case 'N':
        i += 2;
        break;
      case 'U':
        if (i + 6 < n && raw[i + 2] == '+') {
          uint32_t cp = 0;
          bool ok = true;
          for (size_t d = 0; d < 4; ++d) {
            const char h = raw[i + 3 + d];
            if (!std::isxdigit(static_cast<unsigned char>(h))) ok = false;
            cp = cp * 16 + static_cast<uint32_t>(std::isdigit(static_cast<unsigned char>(h))
                                                     ? h - '0'
                                                     : std::tolower(h) - 'a' + 10);
          }
          if (ok) {
            AppendUtf8(cp, &out);
            i += 7;
            break;
          }
        }
        out.push_back('U');
        i += 2;
        break;
      case 'S': {  // stacked fraction \Snum^den; or \Snum/den; or \Snum#den;
        const size_t end = raw.find(';', i + 2);
        std::string body = raw.substr(i + 2, end == std::string::npos ? std::string::npos
                                                                      : end - (i + 2));
        for (char& b : body) {
          if (b == '^' || b == '#') b = '/';
        }
        out += body;
        i = end == std::string::npos ? n : end + 1;
        break;
      }
      default: {
        // \f \F \H \W \Q \T \A \C \c and other codes with an argument up to ';'.
        if (std::isalpha(static_cast<unsigned char>(k))) {
          const size_t end = raw.find(';', i + 2);
          i = end == std::string::npos ? n : end + 1;
        } else {
          out.push_back(k);
          i += 2;
        }
        break;
      }
    }
  }
  return CollapseSpaces(ToUtf8(out));
}

std::string StripText(const std::string& raw) {
  std::string out;
  for (size_t i = 0; i < raw.size(); ++i) {
    if (raw[i] == '%' && i + 2 < raw.size() && raw[i + 1] == '%') {
      const char k = static_cast<char>(std::tolower(static_cast<unsigned char>(raw[i + 2])));
      if (k == 'c') out += "\xC3\x98";
      else if (k == 'd') out += "\xC2\xB0";
      else if (k == 'p') out += "\xC2\xB1";
      else if (k == '%') out += "%";
      else if (k != 'u' && k != 'o' && k != 'k') out += raw.substr(i, 3);
      i += 2;
      continue;
    }
    out.push_back(raw[i]);
  }
  return CollapseSpaces(ToUtf8(out));
}

// --- Parsing with dxflib ---------------------------------------------------------------------

namespace {

/// A 2D affine map p -> A p + t.
struct Affine2 {
  Eigen::Matrix2d A = Eigen::Matrix2d::Identity();
  Vec2 t = Vec2::Zero();

  Vec2 operator()(const Vec2& p) const { return A * p + t; }
  Affine2 operator*(const Affine2& o) const { return {A * o.A, A * o.t + t}; }
  // Largest singular value: how much lengths can grow.
  double MaxScale() const {
    const Eigen::JacobiSVD<Eigen::Matrix2d> svd(A);
    return svd.singularValues()(0);
  }
  static Affine2 Translate(const Vec2& v) { return {Eigen::Matrix2d::Identity(), v}; }
  static Affine2 Rotate(double rad) {
    Eigen::Matrix2d r;
    r << std::cos(rad), -std::sin(rad), std::sin(rad), std::cos(rad);
    return {r, Vec2::Zero()};
  }
  static Affine2 Scale(double sx, double sy) {
    Eigen::Matrix2d s = Eigen::Matrix2d::Zero();
    s(0, 0) = sx;
    s(1, 1) = sy;
    return {s, Vec2::Zero()};
  }
};

enum class RawType { kLine, kPolyline, kArc, kCircle, kInsert, kText, kSpline, kEllipse };

struct RawEntity {
  RawType type = RawType::kLine;
  std::string entity;  // DXF type name
  std::string layer;
  Affine2 ocs;  // object coordinate system -> world (identity for WCS entities)
  std::vector<Vec2> points;
  std::vector<double> bulges;
  bool closed = false;
  double radius = 0.0;
  double angle0_deg = 0.0;
  double angle1_deg = 0.0;
  std::string name;  // block name or text
  double sx = 1.0, sy = 1.0, rotation_deg = 0.0;
  int cols = 1, rows = 1;
  double col_spacing = 0.0, row_spacing = 0.0;
  // SPLINE: points = control points; weights, knots, fit points as read.
  int degree = 3;
  std::vector<double> weights;
  std::vector<double> knots;
  std::vector<Vec2> fit;
  // ELLIPSE: points[0] = centre; semi-axes as vectors in the XY plane; parameter range.
  Vec2 major = Vec2::Zero();
  Vec2 minor = Vec2::Zero();
};

struct RawBlock {
  Vec2 base = Vec2::Zero();
  std::vector<RawEntity> entities;
};

// OCS -> WCS by the DXF "arbitrary axis algorithm", projected onto the XY plane.
Affine2 OcsTransform(const double* n_in, double elevation) {
  Eigen::Vector3d n(n_in[0], n_in[1], n_in[2]);
  if (!(n.norm() > 1e-12) || !n.allFinite()) return Affine2();
  n.normalize();
  if (std::fabs(n.z() - 1.0) < 1e-12) {
    return Affine2();
  }
  Eigen::Vector3d ax;
  if (std::fabs(n.x()) < 1.0 / 64.0 && std::fabs(n.y()) < 1.0 / 64.0) {
    ax = Eigen::Vector3d::UnitY().cross(n);
  } else {
    ax = Eigen::Vector3d::UnitZ().cross(n);
  }
  ax.normalize();
  const Eigen::Vector3d ay = n.cross(ax);
  Affine2 m;
  m.A << ax.x(), ay.x(), ax.y(), ay.y();
  m.t = Vec2(n.x(), n.y()) * elevation;
  return m;
}

class Collector : public DL_CreationAdapter {
 public:
  std::vector<RawEntity> model;
  std::map<std::string, RawBlock> blocks;  // key: upper-case name
  int insunits = -1;

  void setVariableInt(const std::string& key, int value, int /*code*/) override {
    if (key == "$INSUNITS") insunits = value;
  }
  void addBlock(const DL_BlockData& d) override {
    current_block_ = &blocks[Upper(d.name)];
    current_block_->base = Vec2(d.bpx, d.bpy);
    current_block_->entities.clear();
  }
  void endBlock() override { current_block_ = nullptr; }

  void addLine(const DL_LineData& d) override {
    RawEntity e = Start(RawType::kLine, "LINE", false);
    e.points = {Vec2(d.x1, d.y1), Vec2(d.x2, d.y2)};
    Push(std::move(e));
  }
  void addArc(const DL_ArcData& d) override {
    RawEntity e = Start(RawType::kArc, "ARC", true);
    e.points = {Vec2(d.cx, d.cy)};
    e.radius = d.radius;
    e.angle0_deg = d.angle1;
    e.angle1_deg = d.angle2;
    Push(std::move(e));
  }
  void addCircle(const DL_CircleData& d) override {
    RawEntity e = Start(RawType::kCircle, "CIRCLE", true);
    e.points = {Vec2(d.cx, d.cy)};
    e.radius = d.radius;
    Push(std::move(e));
  }
  void addPolyline(const DL_PolylineData& d) override {
    FlushPolyline();
    // Meshes (16) and polyface meshes (64) are not plan geometry.
    const bool mesh = (d.flags & (16 | 64)) != 0;
    polyline_ = std::make_unique<RawEntity>(Start(RawType::kPolyline, "POLYLINE", true));
    polyline_->closed = (d.flags & 1) != 0;
    polyline_skip_ = mesh;
  }
  void addVertex(const DL_VertexData& d) override {
    if (!polyline_) return;
    polyline_->points.emplace_back(d.x, d.y);
    polyline_->bulges.push_back(d.bulge);
  }
  void endEntity() override {
    FlushPolyline();
    FlushSpline();
    FlushHatch();
  }

  void addSpline(const DL_SplineData& d) override {
    FlushSpline();
    // SPLINE is in world coordinates (no OCS); flags: 1 closed, 2 periodic, 4 rational.
    spline_ = std::make_unique<RawEntity>(Start(RawType::kSpline, "SPLINE", false));
    spline_->degree = static_cast<int>(d.degree);
    spline_->closed = (d.flags & 1) != 0;
  }
  void addControlPoint(const DL_ControlPointData& d) override {
    if (!spline_) return;
    spline_->points.emplace_back(d.x, d.y);
    spline_->weights.push_back(d.w);
  }
  void addFitPoint(const DL_FitPointData& d) override {
    if (spline_) spline_->fit.emplace_back(d.x, d.y);
  }
  void addKnot(const DL_KnotData& d) override {
    if (spline_) spline_->knots.push_back(d.k);
  }

  void addEllipse(const DL_EllipseData& d) override {
    // ELLIPSE is in world coordinates; the minor axis is extrusion x major axis, so a mirrored
    // ellipse (extrusion -z) runs clockwise.
    RawEntity e = Start(RawType::kEllipse, "ELLIPSE", false);
    double n[3] = {0.0, 0.0, 1.0};
    getExtrusion()->getDirection(n);
    const Eigen::Vector3d normal(n[0], n[1], n[2]);
    const Eigen::Vector3d major(d.mx, d.my, d.mz);
    const Eigen::Vector3d minor =
        (normal.norm() > 1e-12 ? normal.normalized() : Eigen::Vector3d::UnitZ()).cross(major) *
        d.ratio;
    e.points = {Vec2(d.cx, d.cy)};
    e.major = Vec2(major.x(), major.y());
    e.minor = Vec2(minor.x(), minor.y());
    e.angle0_deg = d.angle1;  // radians here: parameters, not angles
    e.angle1_deg = d.angle2;
    Push(std::move(e));
  }

  // HATCH: each boundary loop becomes a closed polyline (lines and arcs as bulges; elliptic and
  // spline edges flattened finely) on the hatch's layer, in its OCS.
  void addHatch(const DL_HatchData& /*d*/) override {
    FlushHatch();
    hatch_ = std::make_unique<RawEntity>(Start(RawType::kPolyline, "HATCH", true));
    hatch_loops_.clear();
  }
  void addHatchLoop(const DL_HatchLoopData& /*d*/) override {
    if (hatch_) hatch_loops_.emplace_back();
  }
  void addHatchEdge(const DL_HatchEdgeData& d) override {
    if (!hatch_ || hatch_loops_.empty()) return;
    HatchLoop& loop = hatch_loops_.back();
    switch (d.type) {
      case 0:  // polyline boundary: the loop's only path (dxflib may append seed points)
        if (!loop.points.empty()) return;
        for (const std::vector<double>& v : d.vertices) {
          if (v.size() < 2) continue;
          loop.points.emplace_back(v[0], v[1]);
          loop.bulges.push_back(v.size() > 2 ? v[2] : 0.0);
        }
        loop.polyline = true;
        return;
      case 1:
        AddEdgePoint(&loop, Vec2(d.x1, d.y1), 0.0);
        loop.end = Vec2(d.x2, d.y2);
        return;
      case 2: {  // arc: angles in radians; clockwise arcs store mirrored angles
        if (!(d.radius > 0.0)) return;
        const double a0 = d.ccw ? d.angle1 : -d.angle1;
        double sweep = d.angle2 - d.angle1;
        while (sweep <= 0.0) sweep += 2.0 * kPi;
        while (sweep > 2.0 * kPi) sweep -= 2.0 * kPi;
        if (!d.ccw) sweep = -sweep;
        const Vec2 c(d.cx, d.cy);
        auto at = [&](double a) -> Vec2 { return c + d.radius * Vec2(std::cos(a), std::sin(a)); };
        // Bulges of at most a half turn each.
        const int parts = std::fabs(sweep) > kPi - 1e-9 ? 2 : 1;
        for (int k = 0; k < parts; ++k) {
          AddEdgePoint(&loop, at(a0 + sweep * k / parts), std::tan(sweep / parts / 4.0));
        }
        loop.end = at(a0 + sweep);
        return;
      }
      case 3: {  // elliptic arc, 64 chords per turn
        const Vec2 c(d.cx, d.cy);
        const Vec2 major(d.mx, d.my);
        const Vec2 minor = Vec2(-d.my, d.mx) * d.ratio;
        const double t0 = d.ccw ? d.angle1 : -d.angle1;
        double sweep = d.angle2 - d.angle1;
        while (sweep <= 0.0) sweep += 2.0 * kPi;
        if (!d.ccw) sweep = -sweep;
        const int n = std::max(2, static_cast<int>(std::ceil(std::fabs(sweep) / (kPi / 32.0))));
        for (int k = 0; k < n; ++k) {
          const double t = t0 + sweep * k / n;
          AddEdgePoint(&loop, c + std::cos(t) * major + std::sin(t) * minor, 0.0);
        }
        const double t = t0 + sweep;
        loop.end = c + std::cos(t) * major + std::sin(t) * minor;
        return;
      }
      case 4: {  // spline edge
        std::vector<Vec2> control;
        for (const auto& v : d.controlPoints) {
          if (v.size() >= 2) control.emplace_back(v[0], v[1]);
        }
        std::vector<Vec2> fit;
        for (const auto& v : d.fitPoints) {
          if (v.size() >= 2) fit.emplace_back(v[0], v[1]);
        }
        core::Box2 box;
        for (const Vec2& p : control) box.Extend(p);
        for (const Vec2& p : fit) box.Extend(p);
        if (box.Empty()) return;
        const double tol = 1e-3 * std::max((box.max - box.min).norm(), 1e-9);
        const std::vector<Vec2> pts =
            control.size() >= 2
                ? FlattenBSpline(static_cast<int>(d.degree), d.knots, control,
                                 d.rational ? d.weights : std::vector<double>(), tol)
                : FlattenFitPoints(fit);
        if (pts.size() < 2) return;
        for (size_t k = 0; k + 1 < pts.size(); ++k) AddEdgePoint(&loop, pts[k], 0.0);
        loop.end = pts.back();
        return;
      }
      default:
        return;
    }
  }
  void addInsert(const DL_InsertData& d) override {
    RawEntity e = Start(RawType::kInsert, "INSERT", true);
    e.name = d.name;
    e.points = {Vec2(d.ipx, d.ipy)};
    e.sx = d.sx;
    e.sy = d.sy;
    e.rotation_deg = d.angle;
    e.cols = d.cols;
    e.rows = d.rows;
    e.col_spacing = d.colSp;
    e.row_spacing = d.rowSp;
    Push(std::move(e));
  }
  void addText(const DL_TextData& d) override {
    RawEntity e = Start(RawType::kText, "TEXT", true);
    const bool aligned = d.hJustification != 0 || d.vJustification != 0;
    e.points = {aligned ? Vec2(d.apx, d.apy) : Vec2(d.ipx, d.ipy)};
    e.name = StripText(d.text);
    Push(std::move(e));
  }
  void addMTextChunk(const std::string& text) override { mtext_chunks_ += text; }
  void addMText(const DL_MTextData& d) override {
    RawEntity e = Start(RawType::kText, "MTEXT", false);
    e.points = {Vec2(d.ipx, d.ipy)};
    e.name = StripMText(mtext_chunks_ + d.text);
    mtext_chunks_.clear();
    Push(std::move(e));
  }

  // Called after parsing: a polyline, spline or hatch still open at the end of the file.
  void Finish() {
    FlushPolyline();
    FlushSpline();
    FlushHatch();
  }

 private:
  RawEntity Start(RawType type, const char* entity, bool ocs) {
    RawEntity e;
    e.type = type;
    e.entity = entity;
    e.layer = getAttributes().getLayer();
    if (ocs) {
      double n[3] = {0.0, 0.0, 1.0};
      getExtrusion()->getDirection(n);
      e.ocs = OcsTransform(n, getExtrusion()->getElevation());
    }
    paper_ = getAttributes().isInPaperSpace();
    return e;
  }
  void Push(RawEntity e) {
    if (paper_ && current_block_ == nullptr) return;  // paper space: title blocks, viewports
    if (current_block_ != nullptr) {
      current_block_->entities.push_back(std::move(e));
    } else {
      model.push_back(std::move(e));
    }
  }
  void FlushPolyline() {
    if (!polyline_) return;
    std::unique_ptr<RawEntity> p = std::move(polyline_);
    if (!polyline_skip_ && !p->points.empty()) Push(std::move(*p));
  }
  void FlushSpline() {
    if (!spline_) return;
    std::unique_ptr<RawEntity> p = std::move(spline_);
    if (p->points.size() >= 2 || p->fit.size() >= 2) Push(std::move(*p));
  }

  struct HatchLoop {
    std::vector<Vec2> points;
    std::vector<double> bulges;
    Vec2 end = Vec2::Zero();  // end of the last edge (edge loops)
    bool polyline = false;
  };
  // Appends an edge's start point; a gap to the previous edge's end gets a straight piece.
  static void AddEdgePoint(HatchLoop* loop, const Vec2& p, double bulge) {
    if (loop->polyline) return;
    if (!loop->points.empty() && (loop->end - p).norm() > 1e-9 * (1.0 + p.norm()) &&
        (loop->points.back() - loop->end).norm() > 0.0) {
      loop->points.push_back(loop->end);
      loop->bulges.push_back(0.0);
    }
    loop->points.push_back(p);
    loop->bulges.push_back(bulge);
    loop->end = p;
  }
  void FlushHatch() {
    if (!hatch_) return;
    std::unique_ptr<RawEntity> h = std::move(hatch_);
    for (HatchLoop& loop : hatch_loops_) {
      if (!loop.polyline && !loop.points.empty() &&
          (loop.end - loop.points.front()).norm() > 1e-9 * (1.0 + loop.end.norm())) {
        loop.points.push_back(loop.end);
        loop.bulges.push_back(0.0);
      }
      if (loop.points.size() < 3) continue;
      RawEntity e = *h;
      e.points = std::move(loop.points);
      e.bulges = std::move(loop.bulges);
      e.closed = true;
      Push(std::move(e));
    }
    hatch_loops_.clear();
  }

  RawBlock* current_block_ = nullptr;
  std::unique_ptr<RawEntity> polyline_;
  std::unique_ptr<RawEntity> spline_;
  std::unique_ptr<RawEntity> hatch_;
  std::vector<HatchLoop> hatch_loops_;
  bool polyline_skip_ = false;
  bool paper_ = false;
  std::string mtext_chunks_;
};

// Number of chords for an arc of `radius` and `sweep_rad` so the chord error stays below `tol`.
int ArcSegments(double radius, double sweep_rad, double tol) {
  const double sweep = std::fabs(sweep_rad);
  double step = kPi / 2.0;
  if (tol < radius) step = std::min(step, 2.0 * std::acos(1.0 - tol / radius));
  const double n = std::ceil(sweep / std::max(step, 1e-9));
  const double cap = std::ceil(1024.0 * sweep / (2.0 * kPi));
  return static_cast<int>(std::max(1.0, std::min(n, std::max(cap, 1.0))));
}

// Appends points of the arc around `c` from angle a0 over `sweep` (radians, signed), excluding the
// start point.
void AppendArc(const Vec2& c, double r, double a0, double sweep, double tol,
               std::vector<Vec2>* out) {
  const int n = ArcSegments(r, sweep, tol);
  for (int k = 1; k <= n; ++k) {
    const double a = a0 + sweep * k / n;
    out->push_back(c + r * Vec2(std::cos(a), std::sin(a)));
  }
}

class Expander {
 public:
  Expander(const std::map<std::string, RawBlock>& blocks, const ReadOptions& options,
           Drawing* out)
      : blocks_(blocks), options_(options), out_(out) {}

  core::Status Expand(const std::vector<RawEntity>& entities, const Affine2& T,
                      const std::string& parent_layer, int door_insert, int depth) {
    for (const RawEntity& e : entities) {
      if (++out_->entities > options_.max_entities) {
        return core::BadInput("too many entities: more than " +
                              std::to_string(options_.max_entities) +
                              " after block expansion (max_entities)");
      }
      const std::string layer =
          (e.layer == "0" && !parent_layer.empty()) ? parent_layer : e.layer;
      layers_.insert(layer);
      const Affine2 M = T * e.ocs;
      if (e.type == RawType::kInsert) {
        SKETCHNAV_RETURN_IF_ERROR(ExpandInsert(e, M, layer, door_insert, depth));
        continue;
      }
      if (e.type == RawType::kText) {
        out_->texts.push_back({layer, e.name, M(e.points[0])});
        continue;
      }
      // Layer-0 geometry of a block named as a door is a door symbol on any layer.
      const bool door_symbol = in_door_block_ && e.layer == "0";
      if (!door_symbol && !options_.keep_layer(layer)) continue;
      const double tol = options_.chord_tolerance_m / std::max(M.MaxScale(), 1e-300);
      Shape s;
      s.layer = layer;
      s.entity = e.entity;
      s.door_insert = door_insert;
      s.door_symbol = door_symbol;
      std::vector<Vec2> local;
      switch (e.type) {
        case RawType::kLine:
          local = e.points;
          break;
        case RawType::kPolyline: {
          s.closed = e.closed;
          const size_t n = e.points.size();
          local.push_back(e.points[0]);
          const size_t edges = e.closed ? n : n - 1;
          for (size_t i = 0; i < edges; ++i) {
            const Vec2& p = e.points[i];
            const Vec2& q = e.points[(i + 1) % n];
            const double b = e.bulges[i];
            const double chord = (q - p).norm();
            if (std::fabs(b) > 1e-12 && chord > 0.0) {
              const double theta = 4.0 * std::atan(b);  // included angle, CCW positive
              const Vec2 mid = 0.5 * (p + q);
              const Vec2 normal = Vec2(-(q - p).y(), (q - p).x()) / chord;
              const Vec2 c = mid + normal * (0.5 * chord / std::tan(0.5 * theta));
              const double r = (p - c).norm();
              const double a0 = std::atan2(p.y() - c.y(), p.x() - c.x());
              AppendArc(c, r, a0, theta, tol, &local);
              local.back() = q;
            } else {
              local.push_back(q);
            }
          }
          if (e.closed && local.size() > 1) local.pop_back();  // the closing repeat
          // Repeated vertices (a closed polyline that also repeats its first vertex at the end,
          // doubled clicks) carry no geometry: drop them, so walls have no zero-length pieces.
          std::vector<Vec2> clean;
          for (const Vec2& p : local) {
            if (clean.empty() || (p - clean.back()).norm() > 1e-12 * (1.0 + p.norm())) {
              clean.push_back(p);
            }
          }
          while (e.closed && clean.size() > 1 &&
                 (clean.back() - clean.front()).norm() <= 1e-12 * (1.0 + clean.front().norm())) {
            clean.pop_back();
          }
          local = std::move(clean);
          break;
        }
        case RawType::kSpline: {
          local = e.points.size() >= 2 ? FlattenBSpline(e.degree, e.knots, e.points, e.weights, tol)
                                       : FlattenFitPoints(e.fit);
          const bool ends_meet =
              local.size() > 2 && (local.back() - local.front()).norm() <= 1e-9 * (1.0 + local.front().norm());
          if (ends_meet) local.pop_back();
          s.closed = ends_meet;
          break;
        }
        case RawType::kEllipse: {
          const Vec2 c = e.points[0];
          const double t0 = e.angle0_deg;
          double sweep = e.angle1_deg - e.angle0_deg;
          while (sweep <= 1e-12) sweep += 2.0 * kPi;
          while (sweep > 2.0 * kPi + 1e-12) sweep -= 2.0 * kPi;
          const bool full = sweep > 2.0 * kPi - 1e-9;
          // Uniform parameter steps: the chord error is at most that of a circle of the major
          // radius at the same step.
          const int n = ArcSegments(std::max(e.major.norm(), e.minor.norm()), sweep, tol);
          for (int k = 0; k <= n; ++k) {
            const double t = t0 + sweep * k / n;
            local.push_back(c + std::cos(t) * e.major + std::sin(t) * e.minor);
          }
          if (full) local.pop_back();
          s.closed = full;
          break;
        }
        case RawType::kArc: {
          const Vec2 c = e.points[0];
          double a0 = e.angle0_deg * kPi / 180.0;
          double sweep = (e.angle1_deg - e.angle0_deg) * kPi / 180.0;
          while (sweep <= 0.0) sweep += 2.0 * kPi;
          while (sweep > 2.0 * kPi) sweep -= 2.0 * kPi;
          local.push_back(c + e.radius * Vec2(std::cos(a0), std::sin(a0)));
          AppendArc(c, e.radius, a0, sweep, tol, &local);
          s.is_arc = true;
          s.arc_center = M(c);
          s.arc_start = M(local.front());
          s.arc_end = M(local.back());
          break;
        }
        case RawType::kCircle: {
          const Vec2 c = e.points[0];
          local.push_back(c + Vec2(e.radius, 0.0));
          AppendArc(c, e.radius, 0.0, 2.0 * kPi, tol, &local);
          local.pop_back();
          s.closed = true;
          break;
        }
        default:
          break;
      }
      if (local.empty()) continue;
      s.points.reserve(local.size());
      for (const Vec2& p : local) s.points.push_back(M(p));
      out_->shapes.push_back(std::move(s));
    }
    return core::Status::Ok();
  }

  std::vector<std::string> Layers() const { return {layers_.begin(), layers_.end()}; }

  // One line for all INSERTs of undefined blocks: "3 INSERTs place blocks that are not defined
  // (\"A\" 2, \"B\" 1): skipped", or "".
  std::string UndefinedBlocksWarning() const {
    if (undefined_.empty()) return "";
    int total = 0;
    std::string names;
    int shown = 0;
    for (const auto& [name, count] : undefined_) {
      total += count;
      if (shown++ < 5)
        names += (names.empty() ? "\"" : ", \"") + name + "\" " + std::to_string(count);
    }
    if (undefined_.size() > 5) names += ", ...";
    return std::to_string(total) +
           (total == 1 ? " INSERT places a block" : " INSERTs place blocks") + " that " +
           (undefined_.size() == 1 ? "is" : "are") + " not defined (" + names + "): skipped";
  }

 private:
  core::Status ExpandInsert(const RawEntity& e, const Affine2& M, const std::string& layer,
                            int door_insert, int depth) {
    const std::string key = Upper(e.name);
    auto it = blocks_.find(key);
    if (it == blocks_.end()) {
      ++undefined_[e.name];
      return core::Status::Ok();
    }
    if (std::find(stack_.begin(), stack_.end(), key) != stack_.end()) {
      return core::BadInput("block \"" + e.name + "\" inserts itself (recursive block definition)");
    }
    if (depth >= kMaxBlockDepth) {
      return core::BadInput("blocks nested deeper than " + std::to_string(kMaxBlockDepth) +
                            " levels (at block \"" + e.name + "\")");
    }
    if (e.sx == 0.0 || e.sy == 0.0) return core::Status::Ok();  // degenerate: draws nothing
    const int cols = std::max(1, e.cols);
    const int rows = std::max(1, e.rows);
    if (static_cast<int64_t>(cols) * rows > options_.max_entities) {
      return core::BadInput("too many entities: an INSERT array of " + std::to_string(cols) +
                            " x " + std::to_string(rows) + " copies of block \"" + e.name +
                            "\" (max_entities " + std::to_string(options_.max_entities) + ")");
    }
    const bool door_block = options_.is_door_block && options_.is_door_block(e.name);
    const int door =
        (door_insert < 0 && (door_block || options_.is_door_layer(layer))) ? next_door_++
                                                                           : door_insert;
    const bool was_in_door_block = in_door_block_;
    in_door_block_ = in_door_block_ || door_block;
    stack_.push_back(key);
    const double rot = e.rotation_deg * kPi / 180.0;
    for (int r = 0; r < rows; ++r) {
      for (int c = 0; c < cols; ++c) {
        // DXF: insertion point, rotation, then the array offset in the rotated frame, the scale,
        // and the block's base point moved to the origin.
        const Affine2 local = Affine2::Translate(e.points[0]) * Affine2::Rotate(rot) *
                              Affine2::Translate(Vec2(c * e.col_spacing, r * e.row_spacing)) *
                              Affine2::Scale(e.sx, e.sy) * Affine2::Translate(-it->second.base);
        SKETCHNAV_RETURN_IF_ERROR(
            Expand(it->second.entities, M * local, layer, door, depth + 1));
      }
    }
    in_door_block_ = was_in_door_block;
    stack_.pop_back();
    return core::Status::Ok();
  }

  const std::map<std::string, RawBlock>& blocks_;
  const ReadOptions& options_;
  Drawing* out_;
  std::vector<std::string> stack_;
  std::set<std::string> layers_;
  std::map<std::string, int> undefined_;  // undefined block name -> INSERTs placing it
  int next_door_ = 0;
  bool in_door_block_ = false;  // inside an INSERT of a block named as a door
};

}  // namespace

core::Result<Drawing> ReadDxf(const std::string& path, const std::string& bytes,
                              const ReadOptions& options) {
  core::Status check = CheckDxfText(bytes, options);
  if (!check.ok()) return core::Status(check.code(), check.message()).WithFile(path, check.line());

  Collector collector;
  {
    std::stringstream stream(bytes);
    DL_Dxf reader;
    reader.in(stream, &collector);
    collector.Finish();
  }
  Drawing drawing;
  drawing.insunits = collector.insunits;
  if (options.unit_scale_m > 0.0) {
    drawing.unit_scale_m = options.unit_scale_m;
  } else {
    const double from_header = InsunitsToMetres(collector.insunits);
    drawing.unit_scale_m = from_header > 0.0 ? from_header : 1.0;
    if (collector.insunits > 0 && from_header == 0.0) {
      drawing.warnings.push_back("$INSUNITS = " + std::to_string(collector.insunits) +
                                 " is not a known unit: using metres (use --units)");
    }
  }
  Expander expander(collector.blocks, options, &drawing);
  core::Status st = expander.Expand(collector.model, Affine2::Scale(drawing.unit_scale_m,
                                                                     drawing.unit_scale_m),
                                    "", -1, 0);
  if (!st.ok()) return st.WithFile(path);
  drawing.layers = expander.Layers();
  if (const std::string w = expander.UndefinedBlocksWarning(); !w.empty()) {
    drawing.warnings.push_back(w);
  }
  return drawing;
}

}  // namespace sketchnav::sketch::dxf

// Strict point cloud readers and deterministic writers (cloud.hpp). Every length read from a file
// is checked against the bytes that are actually there before anything is allocated, and every
// read goes through a bounds-checked cursor.

#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include "sketchnav/core/file_io.hpp"
#include "sketchnav/io/cloud.hpp"

namespace sketchnav::io {
namespace {

using core::BadInput;
using core::Result;
using core::Status;

// ---------------------------------------------------------------------------------------------
// Text helpers.

bool IsSpace(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v';
}

/// Whitespace-separated tokens of `line`; with `commas`, commas separate too.
std::vector<std::string_view> Tokens(std::string_view line, bool commas = false) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (IsSpace(line[i]) || (commas && line[i] == ','))) ++i;
    const std::size_t start = i;
    while (i < line.size() && !IsSpace(line[i]) && !(commas && line[i] == ',')) ++i;
    if (i > start) out.push_back(line.substr(start, i - start));
  }
  return out;
}

/// A decimal number in C syntax ("nan", "inf" accepted); nullopt when `s` is not one entirely.
std::optional<double> ParseDouble(std::string_view s) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  double v = 0.0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec == std::errc::result_out_of_range) {
    // Overflowing literals ("1e999") are infinite, underflowing ones zero; both are numbers.
    bool neg = !s.empty() && s.front() == '-';
    std::size_t e = s.find_first_of("eE");
    bool big = e != std::string_view::npos && e + 1 < s.size() && s[e + 1] != '-';
    if (ptr != s.data() + s.size()) return std::nullopt;
    if (big)
      return neg ? -std::numeric_limits<double>::infinity()
                 : std::numeric_limits<double>::infinity();
    return neg ? -0.0 : 0.0;
  }
  if (ec != std::errc() || ptr != s.data() + s.size()) return std::nullopt;
  return v;
}

/// An unsigned decimal integer, all of `s`.
std::optional<std::uint64_t> ParseUint(std::string_view s) {
  std::uint64_t v = 0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || ptr != s.data() + s.size() || s.empty()) return std::nullopt;
  return v;
}

std::string Quote(std::string_view s) {
  constexpr std::size_t kMax = 40;
  std::string out = "\"";
  for (char c : s.substr(0, kMax)) {
    const auto u = static_cast<unsigned char>(c);
    out += (u >= 32 && u < 127) ? c : '?';
  }
  if (s.size() > kMax) out += "...";
  return out + "\"";
}

/// Splits `text` into lines from `pos`; yields the line without its '\n' (and '\r').
class LineReader {
 public:
  LineReader(std::string_view text, std::size_t pos) : text_(text), pos_(pos) {}
  bool Next(std::string_view& line) {
    if (pos_ >= text_.size()) return false;
    const std::size_t nl = text_.find('\n', pos_);
    const std::size_t end = nl == std::string_view::npos ? text_.size() : nl;
    line = text_.substr(pos_, end - pos_);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    pos_ = nl == std::string_view::npos ? text_.size() : nl + 1;
    ++line_number_;
    return true;
  }
  std::size_t pos() const { return pos_; }
  int line_number() const { return line_number_; }

 private:
  std::string_view text_;
  std::size_t pos_;
  int line_number_ = 0;
};

/// Collects finite points, counting the others.
struct PointSink {
  LoadedCloud out;
  void Add(double x, double y, double z) {
    ++out.points_in_file;
    if (std::isfinite(x) && std::isfinite(y) && std::isfinite(z)) {
      out.cloud.points.emplace_back(x, y, z);
    } else {
      ++out.dropped_non_finite;
    }
  }
};

// ---------------------------------------------------------------------------------------------
// Binary scalars.

enum class ScalarKind { kInt, kUint, kFloat };

struct Scalar {
  ScalarKind kind = ScalarKind::kFloat;
  int size = 4;  // bytes: 1, 2, 4 or 8
};

/// Reads one scalar at `p` (which holds at least `s.size` bytes) as a double.
double ReadScalar(const unsigned char* p, const Scalar& s, bool big_endian) {
  unsigned char b[8];
  for (int i = 0; i < s.size; ++i) b[i] = big_endian ? p[s.size - 1 - i] : p[i];
  // Assembled little-endian from the bytes, so the host byte order does not matter.
  std::uint64_t u = 0;
  for (int i = s.size - 1; i >= 0; --i) u = (u << 8) | b[i];
  switch (s.kind) {
    case ScalarKind::kFloat:
      if (s.size == 4) {
        const auto u32 = static_cast<std::uint32_t>(u);
        float f;
        std::memcpy(&f, &u32, 4);
        return f;
      } else {
        double d;
        std::memcpy(&d, &u, 8);
        return d;
      }
    case ScalarKind::kUint:
      return static_cast<double>(u);
    case ScalarKind::kInt: {
      const int bits = 8 * s.size;
      if (bits < 64 && (u >> (bits - 1)) & 1u) u |= ~std::uint64_t{0} << bits;  // sign-extend
      std::int64_t i;
      std::memcpy(&i, &u, 8);
      return static_cast<double>(i);
    }
  }
  return 0.0;
}

/// A decimal value stored in a field of type `s`: float32 fields hold the nearest float, so text
/// and binary files of the same cloud read back the same coordinates.
double AsFieldType(double v, const Scalar& s) {
  if (s.kind != ScalarKind::kFloat || s.size != 4 || !std::isfinite(v)) return v;
  if (std::abs(v) > std::numeric_limits<float>::max()) {
    return v > 0 ? std::numeric_limits<double>::infinity()
                 : -std::numeric_limits<double>::infinity();
  }
  return static_cast<float>(v);
}

void AppendLe32(std::string& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xffu));
}

void AppendFloatLe(std::string& out, double v) {
  const auto f = static_cast<float>(v);
  std::uint32_t u;
  std::memcpy(&u, &f, 4);
  AppendLe32(out, u);
}

std::uint32_t ReadLe32(const unsigned char* p) {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
         (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}

// ---------------------------------------------------------------------------------------------
// LZF (the format of liblzf, as PCD binary_compressed uses it). A control byte c < 32 starts a
// run of c + 1 literal bytes; otherwise a back reference of length (c >> 5) + 2 (an extra length
// byte follows when c >> 5 == 7) at offset ((c & 31) << 8 | next byte) + 1 behind the output.

constexpr std::size_t kLzfMaxOffset = 1u << 13;
constexpr std::size_t kLzfMaxLiteral = 32;
constexpr std::size_t kLzfMaxMatch = 7 + 255 + 2;

/// Decompresses `in` into exactly `expected` bytes; an error message when the stream is corrupt.
std::optional<std::string> LzfDecompress(const unsigned char* in, std::size_t in_size,
                                         std::size_t expected, std::string& out) {
  out.assign(expected, '\0');
  std::size_t ip = 0, op = 0;
  while (ip < in_size) {
    const unsigned ctrl = in[ip++];
    if (ctrl < 32) {
      const std::size_t run = ctrl + 1;
      if (ip + run > in_size) return "compressed data ends inside a literal run";
      if (op + run > expected) return "compressed data expands beyond the declared size";
      std::memcpy(&out[op], in + ip, run);
      ip += run;
      op += run;
    } else {
      std::size_t len = ctrl >> 5;
      if (len == 7) {
        if (ip >= in_size) return "compressed data ends inside a back reference";
        len += in[ip++];
      }
      len += 2;
      if (ip >= in_size) return "compressed data ends inside a back reference";
      const std::size_t offset = ((static_cast<std::size_t>(ctrl & 31u) << 8) | in[ip++]) + 1;
      if (offset > op) return "compressed data refers before its start";
      if (op + len > expected) return "compressed data expands beyond the declared size";
      // Byte by byte: a reference may overlap the bytes it produces (run-length case).
      for (std::size_t k = 0; k < len; ++k, ++op) out[op] = out[op - offset];
    }
  }
  if (op != expected) return "compressed data holds fewer bytes than declared";
  return std::nullopt;
}

/// Compresses `in` (deterministic: a fixed hash of 3-byte prefixes, greedy matching).
std::string LzfCompress(const std::string& in) {
  constexpr int kHashBits = 14;
  std::vector<std::int64_t> table(std::size_t{1} << kHashBits, -1);
  const auto* p = reinterpret_cast<const unsigned char*>(in.data());
  const std::size_t n = in.size();
  std::string out;
  out.reserve(n + n / 32 + 16);
  std::size_t lit_start = 0;  // first byte of the pending literal run
  auto flush_literals = [&](std::size_t end) {
    while (lit_start < end) {
      const std::size_t run = std::min(kLzfMaxLiteral, end - lit_start);
      out.push_back(static_cast<char>(run - 1));
      out.append(in, lit_start, run);
      lit_start += run;
    }
  };
  std::size_t ip = 0;
  while (ip + 2 < n) {
    const std::uint32_t key =
        (std::uint32_t{p[ip]} << 16) | (std::uint32_t{p[ip + 1]} << 8) | p[ip + 2];
    const std::uint32_t h = (key * 2654435761u) >> (32 - kHashBits);
    const std::int64_t ref = table[h];
    table[h] = static_cast<std::int64_t>(ip);
    if (ref >= 0 && ip - static_cast<std::size_t>(ref) <= kLzfMaxOffset &&
        std::memcmp(p + ref, p + ip, 3) == 0) {
      const std::size_t r = static_cast<std::size_t>(ref);
      std::size_t len = 3;
      const std::size_t max_len = std::min(kLzfMaxMatch, n - ip);
      while (len < max_len && p[r + len] == p[ip + len]) ++len;
      flush_literals(ip);
      const std::size_t off = ip - r - 1;
      const std::size_t l = len - 2;
      if (l < 7) {
        out.push_back(static_cast<char>((l << 5) | (off >> 8)));
      } else {
        out.push_back(static_cast<char>((7u << 5) | (off >> 8)));
        out.push_back(static_cast<char>(l - 7));
      }
      out.push_back(static_cast<char>(off & 0xffu));
      // Index the positions inside the match too (better ratio, still deterministic).
      for (std::size_t k = ip + 1; k < ip + len && k + 2 < n; ++k) {
        const std::uint32_t kk =
            (std::uint32_t{p[k]} << 16) | (std::uint32_t{p[k + 1]} << 8) | p[k + 2];
        table[(kk * 2654435761u) >> (32 - kHashBits)] = static_cast<std::int64_t>(k);
      }
      ip += len;
      lit_start = ip;
    } else {
      ++ip;
    }
  }
  flush_literals(n);
  return out;
}

// ---------------------------------------------------------------------------------------------
// PCD.

struct PcdField {
  std::string name;
  Scalar type;
  std::size_t count = 1;
  std::size_t offset = 0;  // bytes into a point record (binary)
};

Result<LoadedCloud> ReadPcd(const std::string& path, const std::string& bytes,
                            const CloudReadOptions& options) {
  auto bad = [&](const std::string& msg, int line = 0) -> Status {
    return BadInput("PCD: " + msg).WithFile(path, line);
  };
  LineReader lines(bytes, 0);
  std::string_view line;
  std::vector<std::string_view> names, sizes, types, counts;
  std::optional<std::uint64_t> width, height, points;
  std::string data;
  bool have_version = false;
  while (data.empty()) {
    if (!lines.Next(line)) return bad("header ends before its DATA line");
    const std::vector<std::string_view> tok = Tokens(line);
    if (tok.empty() || tok[0].front() == '#') continue;
    const std::string_view key = tok[0];
    const std::vector<std::string_view> args(tok.begin() + 1, tok.end());
    const int ln = lines.line_number();
    auto one_uint = [&](std::optional<std::uint64_t>& dst) -> Status {
      if (args.size() != 1 || !ParseUint(args[0])) {
        return bad(std::string(key) + " must be one non-negative integer, got " +
                       Quote(line.substr(key.size())),
                   ln);
      }
      dst = *ParseUint(args[0]);
      return Status::Ok();
    };
    if (key == "VERSION") {
      if (args.size() != 1 || !(args[0] == "0.7" || args[0] == ".7" || args[0] == "0.6" ||
                                args[0] == ".6" || args[0] == "0.5" || args[0] == ".5")) {
        return bad("VERSION " + Quote(args.empty() ? "" : args[0]) +
                       " is not supported (0.5, 0.6 and 0.7 are)",
                   ln);
      }
      have_version = true;
    } else if (key == "FIELDS" || key == "COLUMNS") {
      names = args;
    } else if (key == "SIZE") {
      sizes = args;
    } else if (key == "TYPE") {
      types = args;
    } else if (key == "COUNT") {
      counts = args;
    } else if (key == "WIDTH") {
      SKETCHNAV_RETURN_IF_ERROR(one_uint(width));
    } else if (key == "HEIGHT") {
      SKETCHNAV_RETURN_IF_ERROR(one_uint(height));
    } else if (key == "POINTS") {
      SKETCHNAV_RETURN_IF_ERROR(one_uint(points));
    } else if (key == "VIEWPOINT") {
      if (args.size() != 7) return bad("VIEWPOINT must hold 7 numbers", ln);
      for (std::string_view a : args) {
        if (!ParseDouble(a)) return bad("VIEWPOINT value " + Quote(a) + " is not a number", ln);
      }
    } else if (key == "DATA") {
      if (args.size() != 1 ||
          !(args[0] == "ascii" || args[0] == "binary" || args[0] == "binary_compressed")) {
        return bad("DATA " + Quote(args.empty() ? "" : args[0]) +
                       " is not ascii, binary or binary_compressed",
                   ln);
      }
      data = std::string(args[0]);
    } else {
      return bad("unknown header line " + Quote(line), ln);
    }
  }
  const std::size_t data_start = lines.pos();
  if (!have_version) return bad("no VERSION line in the header");
  if (names.empty()) return bad("no FIELDS line in the header");
  if (sizes.size() != names.size()) {
    return bad("SIZE has " + std::to_string(sizes.size()) + " entries for " +
               std::to_string(names.size()) + " fields");
  }
  if (types.size() != names.size()) {
    return bad("TYPE has " + std::to_string(types.size()) + " entries for " +
               std::to_string(names.size()) + " fields");
  }
  if (!counts.empty() && counts.size() != names.size()) {
    return bad("COUNT has " + std::to_string(counts.size()) + " entries for " +
               std::to_string(names.size()) + " fields");
  }
  if (!width) return bad("no WIDTH line in the header");
  if (!height) height = 1;
  std::vector<PcdField> fields(names.size());
  std::size_t stride = 0, values_per_point = 0;
  int ix = -1, iy = -1, iz = -1;
  for (std::size_t i = 0; i < names.size(); ++i) {
    PcdField& f = fields[i];
    f.name = std::string(names[i]);
    const std::optional<std::uint64_t> size = ParseUint(sizes[i]);
    if (!size || !(*size == 1 || *size == 2 || *size == 4 || *size == 8)) {
      return bad("SIZE of field " + f.name + " = " + Quote(sizes[i]) + ": must be 1, 2, 4 or 8");
    }
    f.type.size = static_cast<int>(*size);
    if (types[i] == "F") {
      f.type.kind = ScalarKind::kFloat;
      if (*size != 4 && *size != 8) {
        return bad("field " + f.name + " is TYPE F with SIZE " + std::to_string(*size) +
                   ": floats are 4 or 8 bytes");
      }
    } else if (types[i] == "I") {
      f.type.kind = ScalarKind::kInt;
    } else if (types[i] == "U") {
      f.type.kind = ScalarKind::kUint;
    } else {
      return bad("TYPE of field " + f.name + " = " + Quote(types[i]) + ": must be I, U or F");
    }
    if (!counts.empty()) {
      const std::optional<std::uint64_t> c = ParseUint(counts[i]);
      if (!c || *c < 1 || *c > 1'000'000) {
        return bad("COUNT of field " + f.name + " = " + Quote(counts[i]) +
                   ": must be an integer in [1, 1000000]");
      }
      f.count = static_cast<std::size_t>(*c);
    }
    f.offset = stride;
    stride += f.count * static_cast<std::size_t>(f.type.size);
    values_per_point += f.count;
    int* slot = f.name == "x" ? &ix : f.name == "y" ? &iy : f.name == "z" ? &iz : nullptr;
    if (slot != nullptr) {
      if (*slot >= 0) return bad("field " + f.name + " appears twice");
      if (f.type.kind != ScalarKind::kFloat || f.count != 1) {
        return bad("field " + f.name + " must be one F4 or F8 value per point");
      }
      *slot = static_cast<int>(i);
    }
  }
  if (ix < 0 || iy < 0 || iz < 0) return bad("fields x, y and z are required");
  if (*height > 0 && *width > std::numeric_limits<std::uint64_t>::max() / *height) {
    return bad("WIDTH x HEIGHT overflows");
  }
  const std::uint64_t wh = *width * *height;
  if (points && *points != wh) {
    return bad("POINTS = " + std::to_string(*points) +
               " but WIDTH x HEIGHT = " + std::to_string(*width) + " x " + std::to_string(*height));
  }
  const std::uint64_t n = wh;
  if (n > options.max_points) {
    return bad("POINTS = " + std::to_string(n) + " exceeds the limit of " +
               std::to_string(options.max_points) + " points");
  }
  const std::size_t remaining = bytes.size() - data_start;
  PointSink sink;
  sink.out.format = "pcd-" + data;
  const PcdField& fx = fields[ix];
  const PcdField& fy = fields[iy];
  const PcdField& fz = fields[iz];

  if (data == "ascii") {
    // At least two bytes (a digit and a separator) per value: a cheap bound before reserving.
    if (values_per_point > 0 && n > remaining / (2 * values_per_point) + 1) {
      return bad("header declares " + std::to_string(n) + " points but the ascii data holds only " +
                 std::to_string(remaining) + " bytes");
    }
    sink.out.cloud.points.reserve(static_cast<std::size_t>(n));
    // Index of the x / y / z value among the tokens of a line.
    std::size_t tx = 0, ty = 0, tz = 0, t = 0;
    for (std::size_t i = 0; i < fields.size(); ++i) {
      if (static_cast<int>(i) == ix) tx = t;
      if (static_cast<int>(i) == iy) ty = t;
      if (static_cast<int>(i) == iz) tz = t;
      t += fields[i].count;
    }
    std::uint64_t read = 0;
    while (lines.Next(line)) {
      const std::vector<std::string_view> tok = Tokens(line);
      if (tok.empty()) continue;
      const int ln = lines.line_number();
      if (read == n)
        return bad("more data lines than the " + std::to_string(n) + " points declared", ln);
      if (tok.size() != values_per_point) {
        return bad("point " + std::to_string(read) + " has " + std::to_string(tok.size()) +
                       " values, the fields need " + std::to_string(values_per_point),
                   ln);
      }
      for (std::string_view v : tok) {
        if (!ParseDouble(v)) return bad("value " + Quote(v) + " is not a number", ln);
      }
      sink.Add(AsFieldType(*ParseDouble(tok[tx]), fx.type),
               AsFieldType(*ParseDouble(tok[ty]), fy.type),
               AsFieldType(*ParseDouble(tok[tz]), fz.type));
      ++read;
    }
    if (read != n) {
      return bad("header declares " + std::to_string(n) + " points but the data holds " +
                 std::to_string(read) + " (truncated file?)");
    }
    return std::move(sink.out);
  }

  if (stride > 0 && n > std::numeric_limits<std::size_t>::max() / stride) {
    return bad("POINTS x point size overflows");
  }
  const std::size_t need = static_cast<std::size_t>(n) * stride;
  const auto* base = reinterpret_cast<const unsigned char*>(bytes.data()) + data_start;
  if (data == "binary") {
    if (remaining < need) {
      return bad("header declares " + std::to_string(n) + " points of " + std::to_string(stride) +
                 " bytes (" + std::to_string(need) + " bytes) but the data holds " +
                 std::to_string(remaining) + " bytes (truncated file?)");
    }
    if (remaining > need) {
      return bad("the data holds " + std::to_string(remaining - need) +
                 " bytes after the declared " + std::to_string(n) + " points");
    }
    sink.out.cloud.points.reserve(static_cast<std::size_t>(n));
    for (std::size_t i = 0; i < n; ++i) {
      const unsigned char* rec = base + i * stride;
      sink.Add(ReadScalar(rec + fx.offset, fx.type, false),
               ReadScalar(rec + fy.offset, fy.type, false),
               ReadScalar(rec + fz.offset, fz.type, false));
    }
    return std::move(sink.out);
  }

  // binary_compressed: two little-endian uint32 sizes, then the LZF stream of the fields stored
  // one after another (all x, then all y, ...).
  if (remaining < 8) return bad("binary_compressed data is shorter than its 8-byte size header");
  const std::uint32_t compressed = ReadLe32(base);
  const std::uint32_t uncompressed = ReadLe32(base + 4);
  if (uncompressed != need) {
    return bad("binary_compressed data declares " + std::to_string(uncompressed) +
               " uncompressed bytes but " + std::to_string(n) + " points of " +
               std::to_string(stride) + " bytes need " + std::to_string(need));
  }
  if (compressed > remaining - 8) {
    return bad("binary_compressed data declares " + std::to_string(compressed) +
               " compressed bytes but holds " + std::to_string(remaining - 8) +
               " (truncated file?)");
  }
  // LZF expands at most 264 bytes per 3 input bytes: a bound before allocating.
  if (uncompressed / 88 > compressed + 1) {
    return bad("binary_compressed data declares " + std::to_string(uncompressed) +
               " uncompressed bytes, more than " + std::to_string(compressed) +
               " compressed bytes can hold");
  }
  std::string raw;
  if (need > 0) {
    if (const std::optional<std::string> err = LzfDecompress(base + 8, compressed, need, raw)) {
      return bad("binary_compressed: " + *err);
    }
  } else if (compressed != 0) {
    return bad("binary_compressed: compressed data for an empty cloud");
  }
  const auto* soa = reinterpret_cast<const unsigned char*>(raw.data());
  auto column = [&](const PcdField& f) { return soa + f.offset * static_cast<std::size_t>(n); };
  const unsigned char* cx = column(fx);
  const unsigned char* cy = column(fy);
  const unsigned char* cz = column(fz);
  sink.out.cloud.points.reserve(static_cast<std::size_t>(n));
  for (std::size_t i = 0; i < n; ++i) {
    sink.Add(ReadScalar(cx + i * static_cast<std::size_t>(fx.type.size), fx.type, false),
             ReadScalar(cy + i * static_cast<std::size_t>(fy.type.size), fy.type, false),
             ReadScalar(cz + i * static_cast<std::size_t>(fz.type.size), fz.type, false));
  }
  return std::move(sink.out);
}

// ---------------------------------------------------------------------------------------------
// PLY.

struct PlyProperty {
  std::string name;
  Scalar type;
  bool is_list = false;
  Scalar count_type;  // lists only
};

struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::vector<PlyProperty> properties;
};

std::optional<Scalar> ParsePlyType(std::string_view s) {
  using K = ScalarKind;
  static const std::array<std::pair<const char*, Scalar>, 16> kTypes = {{
      {"char", {K::kInt, 1}},
      {"int8", {K::kInt, 1}},
      {"uchar", {K::kUint, 1}},
      {"uint8", {K::kUint, 1}},
      {"short", {K::kInt, 2}},
      {"int16", {K::kInt, 2}},
      {"ushort", {K::kUint, 2}},
      {"uint16", {K::kUint, 2}},
      {"int", {K::kInt, 4}},
      {"int32", {K::kInt, 4}},
      {"uint", {K::kUint, 4}},
      {"uint32", {K::kUint, 4}},
      {"float", {K::kFloat, 4}},
      {"float32", {K::kFloat, 4}},
      {"double", {K::kFloat, 8}},
      {"float64", {K::kFloat, 8}},
  }};
  for (const auto& [name, type] : kTypes) {
    if (s == name) return type;
  }
  return std::nullopt;
}

Result<LoadedCloud> ReadPly(const std::string& path, const std::string& bytes,
                            const CloudReadOptions& options) {
  auto bad = [&](const std::string& msg, int line = 0) -> Status {
    return BadInput("PLY: " + msg).WithFile(path, line);
  };
  LineReader lines(bytes, 0);
  std::string_view line;
  lines.Next(line);  // "ply", checked by the caller
  std::string format;
  std::vector<PlyElement> elements;
  bool ended = false;
  while (!ended) {
    if (!lines.Next(line)) return bad("header ends before end_header");
    const int ln = lines.line_number();
    const std::vector<std::string_view> tok = Tokens(line);
    if (tok.empty()) continue;
    if (tok[0] == "comment" || tok[0] == "obj_info") continue;
    if (tok[0] == "format") {
      if (tok.size() != 3 ||
          !(tok[1] == "ascii" || tok[1] == "binary_little_endian" ||
            tok[1] == "binary_big_endian") ||
          tok[2] != "1.0") {
        return bad("format line " + Quote(line) +
                       " is not ascii / binary_little_endian / binary_big_endian 1.0",
                   ln);
      }
      format = std::string(tok[1]);
    } else if (tok[0] == "element") {
      if (tok.size() != 3 || !ParseUint(tok[2])) {
        return bad("element line " + Quote(line) + " is not `element NAME COUNT`", ln);
      }
      elements.push_back({std::string(tok[1]), *ParseUint(tok[2]), {}});
    } else if (tok[0] == "property") {
      if (elements.empty()) return bad("property before any element", ln);
      PlyProperty p;
      if (tok.size() == 5 && tok[1] == "list") {
        const std::optional<Scalar> ct = ParsePlyType(tok[2]);
        const std::optional<Scalar> it = ParsePlyType(tok[3]);
        if (!ct || !it || ct->kind == ScalarKind::kFloat) {
          return bad("list property " + Quote(line) + " has a bad count or item type", ln);
        }
        p.is_list = true;
        p.count_type = *ct;
        p.type = *it;
        p.name = std::string(tok[4]);
      } else if (tok.size() == 3) {
        const std::optional<Scalar> t = ParsePlyType(tok[1]);
        if (!t) return bad("property type " + Quote(tok[1]) + " is unknown", ln);
        p.type = *t;
        p.name = std::string(tok[2]);
      } else {
        return bad("property line " + Quote(line) + " is malformed", ln);
      }
      elements.back().properties.push_back(p);
    } else if (tok[0] == "end_header") {
      ended = true;
    } else {
      return bad("unknown header line " + Quote(line), ln);
    }
  }
  if (format.empty()) return bad("no format line in the header");
  int vertex = -1;
  for (std::size_t i = 0; i < elements.size(); ++i) {
    if (elements[i].name == "vertex") {
      if (vertex >= 0) return bad("two vertex elements");
      vertex = static_cast<int>(i);
    }
  }
  if (vertex < 0) return bad("no vertex element");
  const PlyElement& ve = elements[vertex];
  int ix = -1, iy = -1, iz = -1;
  for (std::size_t i = 0; i < ve.properties.size(); ++i) {
    const PlyProperty& p = ve.properties[i];
    int* slot = p.name == "x" ? &ix : p.name == "y" ? &iy : p.name == "z" ? &iz : nullptr;
    if (slot == nullptr) continue;
    if (*slot >= 0) return bad("vertex property " + p.name + " appears twice");
    if (p.is_list) return bad("vertex property " + p.name + " is a list");
    *slot = static_cast<int>(i);
  }
  if (ix < 0 || iy < 0 || iz < 0) return bad("vertex properties x, y and z are required");
  if (ve.count > options.max_points) {
    return bad("element vertex " + std::to_string(ve.count) + " exceeds the limit of " +
               std::to_string(options.max_points) + " points");
  }
  const std::size_t data_start = lines.pos();
  const std::size_t remaining = bytes.size() - data_start;
  PointSink sink;
  sink.out.format = "ply-" + format;

  if (format == "ascii") {
    if (ve.count > remaining / (2 * ve.properties.size()) + 1) {
      return bad("element vertex " + std::to_string(ve.count) + " but the ascii data holds only " +
                 std::to_string(remaining) + " bytes");
    }
    sink.out.cloud.points.reserve(static_cast<std::size_t>(ve.count));
    for (std::size_t e = 0; e < elements.size(); ++e) {
      const PlyElement& el = elements[e];
      for (std::uint64_t r = 0; r < el.count; ++r) {
        std::vector<std::string_view> tok;
        do {
          if (!lines.Next(line)) {
            return bad("data ends at " + el.name + " " + std::to_string(r) + " of " +
                       std::to_string(el.count) + " (truncated file?)");
          }
          tok = Tokens(line);
        } while (tok.empty());
        const int ln = lines.line_number();
        std::size_t t = 0;
        double xyz[3] = {0, 0, 0};
        for (std::size_t pi = 0; pi < el.properties.size(); ++pi) {
          const PlyProperty& p = el.properties[pi];
          std::size_t items = 1;
          if (p.is_list) {
            if (t >= tok.size())
              return bad(el.name + " " + std::to_string(r) + " has too few values", ln);
            const std::optional<std::uint64_t> c = ParseUint(tok[t]);
            if (!c) return bad("list count " + Quote(tok[t]) + " is not a count", ln);
            ++t;
            items = static_cast<std::size_t>(*c);
          }
          if (items > tok.size() - std::min(t, tok.size())) {
            return bad(el.name + " " + std::to_string(r) + " has too few values", ln);
          }
          for (std::size_t k = 0; k < items; ++k, ++t) {
            const std::optional<double> v = ParseDouble(tok[t]);
            if (!v) return bad("value " + Quote(tok[t]) + " is not a number", ln);
            if (static_cast<int>(e) == vertex) {
              const double typed = AsFieldType(*v, p.type);
              if (static_cast<int>(pi) == ix) xyz[0] = typed;
              if (static_cast<int>(pi) == iy) xyz[1] = typed;
              if (static_cast<int>(pi) == iz) xyz[2] = typed;
            }
          }
        }
        if (t != tok.size()) {
          return bad(el.name + " " + std::to_string(r) + " has " + std::to_string(tok.size()) +
                         " values, its properties need " + std::to_string(t),
                     ln);
        }
        if (static_cast<int>(e) == vertex) sink.Add(xyz[0], xyz[1], xyz[2]);
      }
    }
    while (lines.Next(line)) {
      if (!Tokens(line).empty())
        return bad("data continues after the last element", lines.line_number());
    }
    return std::move(sink.out);
  }

  const bool big = format == "binary_big_endian";
  const auto* base = reinterpret_cast<const unsigned char*>(bytes.data()) + data_start;
  std::size_t pos = 0;
  for (std::size_t e = 0; e < elements.size(); ++e) {
    const PlyElement& el = elements[e];
    bool fixed = true;
    std::size_t row = 0;
    for (const PlyProperty& p : el.properties) {
      fixed = fixed && !p.is_list;
      row += static_cast<std::size_t>(p.type.size);
    }
    const std::size_t left = remaining - pos;
    // Every row holds at least its fixed part (a list holds at least its count).
    std::size_t min_row = 0;
    for (const PlyProperty& p : el.properties) {
      min_row += static_cast<std::size_t>(p.is_list ? p.count_type.size : p.type.size);
    }
    if (min_row > 0 && el.count > left / min_row) {
      return bad("element " + el.name + " " + std::to_string(el.count) + " needs at least " +
                 std::to_string(min_row) + " bytes each but only " + std::to_string(left) +
                 " bytes are left (truncated file?)");
    }
    if (static_cast<int>(e) == vertex)
      sink.out.cloud.points.reserve(static_cast<std::size_t>(el.count));
    if (fixed && static_cast<int>(e) != vertex) {
      pos += static_cast<std::size_t>(el.count) * row;
      continue;
    }
    for (std::uint64_t r = 0; r < el.count; ++r) {
      double xyz[3] = {0, 0, 0};
      for (std::size_t pi = 0; pi < el.properties.size(); ++pi) {
        const PlyProperty& p = el.properties[pi];
        std::size_t items = 1;
        if (p.is_list) {
          if (remaining - pos < static_cast<std::size_t>(p.count_type.size)) {
            return bad("data ends inside " + el.name + " " + std::to_string(r) +
                       " (truncated file?)");
          }
          const double c = ReadScalar(base + pos, p.count_type, big);
          pos += static_cast<std::size_t>(p.count_type.size);
          if (c < 0) return bad("negative list count in " + el.name + " " + std::to_string(r));
          items = static_cast<std::size_t>(c);
        }
        const auto isz = static_cast<std::size_t>(p.type.size);
        if (items > (remaining - pos) / isz) {
          return bad("data ends inside " + el.name + " " + std::to_string(r) +
                     " (truncated file?)");
        }
        if (!p.is_list && static_cast<int>(e) == vertex) {
          const int ipi = static_cast<int>(pi);
          if (ipi == ix || ipi == iy || ipi == iz) {
            xyz[ipi == ix ? 0 : ipi == iy ? 1 : 2] = ReadScalar(base + pos, p.type, big);
          }
        }
        pos += items * isz;
      }
      if (static_cast<int>(e) == vertex) sink.Add(xyz[0], xyz[1], xyz[2]);
    }
  }
  if (pos != remaining) {
    return bad("the data holds " + std::to_string(remaining - pos) +
               " bytes after the last element");
  }
  return std::move(sink.out);
}

// ---------------------------------------------------------------------------------------------
// xyz text.

Result<LoadedCloud> ReadXyz(const std::string& path, const std::string& bytes,
                            const CloudReadOptions& options) {
  PointSink sink;
  sink.out.format = "xyz";
  LineReader lines(bytes, 0);
  std::string_view line;
  std::size_t columns = 0;
  while (lines.Next(line)) {
    const std::size_t hash = line.find('#');
    if (hash != std::string_view::npos) line = line.substr(0, hash);
    const std::vector<std::string_view> tok = Tokens(line, /*commas=*/true);
    if (tok.empty()) continue;
    const int ln = lines.line_number();
    if (tok.size() < 3) {
      return BadInput("xyz: line has " + std::to_string(tok.size()) +
                      " values, need at least x y z: " + Quote(line))
          .WithFile(path, ln);
    }
    if (columns == 0) columns = tok.size();
    if (tok.size() != columns) {
      return BadInput("xyz: line has " + std::to_string(tok.size()) + " values, earlier lines " +
                      std::to_string(columns))
          .WithFile(path, ln);
    }
    double v[3];
    for (std::size_t i = 0; i < tok.size(); ++i) {
      const std::optional<double> d = ParseDouble(tok[i]);
      if (!d)
        return BadInput("xyz: value " + Quote(tok[i]) + " is not a number").WithFile(path, ln);
      if (i < 3) v[i] = *d;
    }
    if (sink.out.points_in_file >= options.max_points) {
      return BadInput("xyz: more than the limit of " + std::to_string(options.max_points) +
                      " points")
          .WithFile(path, ln);
    }
    sink.Add(v[0], v[1], v[2]);
  }
  return std::move(sink.out);
}

bool LooksLikePcd(const std::string& bytes) {
  LineReader lines(bytes, 0);
  std::string_view line;
  for (int i = 0; i < 64 && lines.Next(line); ++i) {
    const std::vector<std::string_view> tok = Tokens(line);
    if (tok.empty()) continue;
    if (tok[0].front() == '#') {
      if (line.find(".PCD") != std::string_view::npos) return true;
      continue;
    }
    return tok[0] == "VERSION" || tok[0] == "FIELDS";
  }
  return false;
}

// Shortest text that reads back as the same float32 ("nan", "inf" for the others).
void AppendFloatText(std::string& out, double v) {
  const auto f = static_cast<float>(v);
  if (std::isnan(f)) {
    out += "nan";
    return;
  }
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof(buf), f);
  out.append(buf, r.ptr);
}

}  // namespace

core::Status CloudReadOptions::Validate() const {
  if (max_points == 0) return BadInput("max_points = 0: must be > 0");
  return Status::Ok();
}

core::Result<LoadedCloud> ReadCloud(const std::string& path, const CloudReadOptions& options) {
  SKETCHNAV_RETURN_IF_ERROR(options.Validate());
  SKETCHNAV_ASSIGN_OR_RETURN(const std::string bytes, core::ReadFile(path));
  return ParseCloud(bytes, path, options);
}

core::Result<LoadedCloud> ParseCloud(const std::string& bytes, const std::string& path,
                                     const CloudReadOptions& options) {
  SKETCHNAV_RETURN_IF_ERROR(options.Validate());
  auto parse = [&]() -> Result<LoadedCloud> {
    if (bytes.compare(0, 4, "ply\n") == 0 || bytes.compare(0, 5, "ply\r\n") == 0) {
      return ReadPly(path, bytes, options);
    }
    if (LooksLikePcd(bytes)) return ReadPcd(path, bytes, options);
    const std::string ext = core::LowerExtension(path);
    if (ext == "pcd") return BadInput("not a PCD file (no PCD header)").WithFile(path);
    if (ext == "ply") return BadInput("not a PLY file (no \"ply\" magic line)").WithFile(path);
    if (ext != "xyz" && ext != "txt" && ext != "csv") {
      return BadInput("not a PCD, PLY or xyz file (extension \"" + ext +
                      "\"; xyz text needs .xyz, .txt or .csv)")
          .WithFile(path);
    }
    return ReadXyz(path, bytes, options);
  };
  Result<LoadedCloud> r = parse();
  if (!r.ok()) return r;
  if (r->points_in_file == 0) return BadInput("empty cloud").WithFile(path);
  if (r->cloud.points.empty()) {
    return BadInput("no finite points (" + std::to_string(r->points_in_file) +
                    " points, all NaN or infinite)")
        .WithFile(path);
  }
  return r;
}

std::string EncodeCloud(const Cloud& cloud, CloudEncoding encoding) {
  const std::size_t n = cloud.points.size();
  std::string out;
  const std::string count = std::to_string(n);
  auto pcd_header = [&](const char* data) {
    out +=
        "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\n"
        "TYPE F F F\nCOUNT 1 1 1\nWIDTH " +
        count + "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " + count + "\nDATA " + data + "\n";
  };
  auto ply_header = [&](const char* format) {
    out += std::string("ply\nformat ") + format + " 1.0\ncomment sketchnav\nelement vertex " +
           count + "\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
  };
  auto text_rows = [&]() {
    for (const Eigen::Vector3d& p : cloud.points) {
      AppendFloatText(out, p.x());
      out += ' ';
      AppendFloatText(out, p.y());
      out += ' ';
      AppendFloatText(out, p.z());
      out += '\n';
    }
  };
  switch (encoding) {
    case CloudEncoding::kPcdAscii:
      pcd_header("ascii");
      text_rows();
      break;
    case CloudEncoding::kPcdBinary:
      pcd_header("binary");
      out.reserve(out.size() + 12 * n);
      for (const Eigen::Vector3d& p : cloud.points) {
        for (int k = 0; k < 3; ++k) AppendFloatLe(out, p[k]);
      }
      break;
    case CloudEncoding::kPcdBinaryCompressed: {
      pcd_header("binary_compressed");
      std::string soa;
      soa.reserve(12 * n);
      for (int k = 0; k < 3; ++k) {
        for (const Eigen::Vector3d& p : cloud.points) AppendFloatLe(soa, p[k]);
      }
      const std::string z = LzfCompress(soa);
      AppendLe32(out, static_cast<std::uint32_t>(z.size()));
      AppendLe32(out, static_cast<std::uint32_t>(soa.size()));
      out += z;
      break;
    }
    case CloudEncoding::kPlyAscii:
      ply_header("ascii");
      text_rows();
      break;
    case CloudEncoding::kPlyBinary:
      ply_header("binary_little_endian");
      out.reserve(out.size() + 12 * n);
      for (const Eigen::Vector3d& p : cloud.points) {
        for (int k = 0; k < 3; ++k) AppendFloatLe(out, p[k]);
      }
      break;
    case CloudEncoding::kXyz:
      for (const Eigen::Vector3d& p : cloud.points) {
        char buf[96];
        for (int k = 0; k < 3; ++k) {
          if (std::isnan(p[k])) {
            out += "nan";
          } else {
            const auto r = std::to_chars(buf, buf + sizeof(buf), p[k], std::chars_format::fixed, 6);
            out.append(buf, r.ptr);
          }
          out += k < 2 ? ' ' : '\n';
        }
      }
      break;
  }
  return out;
}

}  // namespace sketchnav::io

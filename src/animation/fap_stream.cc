#include "animation/fap_stream.h"

#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>

namespace headclone {

namespace {

// The stream's lines, blank lines and '#' comments skipped; errors name the current line.
class FapLines {
 public:
  FapLines(const std::string& text, const std::string& what) : in_(text), what_(what) {}
  bool Next(std::string* l) {
    while (std::getline(in_, *l)) {
      ++line_no_;
      if (l->find_first_not_of(" \t\r") != std::string::npos &&
          (*l)[l->find_first_not_of(" \t")] != '#')
        return true;
    }
    return false;
  }
  Status Fail(const std::string& msg) const {
    return Status::InputError(what_ + ":" + std::to_string(line_no_) + ": " + msg);
  }

 private:
  std::istringstream in_;
  const std::string& what_;
  int line_no_ = 0;
};

// The header line "2.1 NAME FPS FRAMES": the name, the rate and the frames (allocated, unset).
// `text_size` bounds the frames a header may promise.
Status ParseHeader(const std::string& line, size_t text_size, const FapLines& lines, FapStream* s) {
  std::istringstream h(line);
  std::vector<std::string> tok;
  for (std::string t; h >> t;) tok.push_back(t);
  if (tok.size() < 4) return lines.Fail("header needs version, name, frame rate and frame count");
  char* end = nullptr;
  const std::string& rate = tok[tok.size() - 2];
  s->fps = std::strtod(rate.c_str(), &end);
  // A plain decimal (strtod also takes "inf", "nan" and hexadecimal floats).
  if (*end != 0 || rate.find_first_not_of("0123456789.+-eE") != std::string::npos ||
      !(s->fps > 0 && s->fps <= 1000))
    return lines.Fail("frame rate '" + rate + "' is not a number in 0..1000");
  const long frames = std::strtol(tok.back().c_str(), &end, 10);
  if (*end != 0 || frames < 1 || frames > 1000000)
    return lines.Fail("frame count is not a positive integer");
  // Each frame takes a mask line of 68 bits (a character each at the least): a header may not
  // promise more frames than the text can hold (the frames are allocated before they are read).
  if (static_cast<double>(frames) * 68 > static_cast<double>(text_size))
    return lines.Fail("the header promises " + std::to_string(frames) +
                      " frames; the file is too " + "short to hold them");
  s->name = tok[1];
  for (size_t i = 2; i + 2 < tok.size(); ++i) s->name += " " + tok[i];  // names with spaces
  s->values = Eigen::MatrixXd::Constant(frames, 69, std::numeric_limits<double>::quiet_NaN());
  s->expression.assign(frames, {-1, -1, -1, -1});
  return Status::Ok();
}

// Frame f: its mask line and its value line.
Status ParseFrame(FapLines& lines, int f, FapStream* s) {
  std::string line;
  if (!lines.Next(&line))
    return lines.Fail("the header promises " + std::to_string(s->num_frames()) + " frames, found " +
                      std::to_string(f));
  std::istringstream m(line);
  std::vector<int> mask;
  for (int b; m >> b;) {
    if (b != 0 && b != 1) return lines.Fail("mask values must be 0 or 1");
    mask.push_back(b);
  }
  if (!m.eof()) return lines.Fail("mask line has a non-number");
  if (mask.size() != 68)
    return lines.Fail("mask line has " + std::to_string(mask.size()) + " bits, not 68");
  if (!lines.Next(&line))
    return lines.Fail("frame " + std::to_string(f) + " has a mask but no values");
  std::istringstream v(line);
  std::vector<double> vals;
  for (double x; v >> x;) vals.push_back(x);
  if (!v.eof()) return lines.Fail("value line has a non-number");
  size_t need = 1;
  for (int i = 0; i < 68; ++i) need += mask[i] ? (i == 0 ? 4 : i == 1 ? 6 : 1) : 0;
  if (vals.size() != need)
    return lines.Fail("value line has " + std::to_string(vals.size()) +
                      " numbers; the mask asks for " + std::to_string(need) +
                      " (frame number first)");
  size_t k = 1;
  for (int i = 0; i < 68; ++i) {
    if (!mask[i]) continue;
    const int fap = i + 1;
    if (fap == 1) {
      k += 4;  // viseme: select1, select2, blend, def (visemes come from scripts)
    } else if (fap == 2) {
      // expression_select1, intensity1, select2, intensity2 (ISO 14496-2: selects 0..6,
      // intensities 0..63); anything else is refused before it is made an int.
      for (int e = 0; e < 4; ++e) {
        const double x = vals[k + e], top = e % 2 == 0 ? 6 : 63;
        if (!(x >= 0 && x <= top))
          return lines.Fail("expression value " + std::to_string(x) + " is outside 0.." +
                            std::to_string(static_cast<int>(top)));
      }
      s->expression[f] = {static_cast<int>(vals[k]), static_cast<int>(vals[k + 1]),
                          static_cast<int>(vals[k + 2]), static_cast<int>(vals[k + 3])};
      k += 6;
    } else {
      s->values(f, fap) = vals[k++];
    }
  }
  return Status::Ok();
}

}  // namespace

Status ParseFapStream(const std::string& text, const std::string& what, FapStream* out) {
  FapLines lines(text, what);
  std::string line;
  FapStream s;
  if (!lines.Next(&line)) return lines.Fail("empty: no header line \"2.1 NAME FPS FRAMES\"");
  if (Status st = ParseHeader(line, text.size(), lines, &s); !st.ok()) return st;
  for (int f = 0; f < s.num_frames(); ++f)
    if (Status st = ParseFrame(lines, f, &s); !st.ok()) return st;
  *out = std::move(s);
  return Status::Ok();
}

Status ReadFapStream(const std::string& path, FapStream* stream) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::InputError(path + ": cannot be read");
  std::stringstream ss;
  ss << in.rdbuf();
  return ParseFapStream(ss.str(), path, stream);
}

}  // namespace headclone

// The pre-scan of VRML97 / Open Inventor text (vrml_prescan.h): one pass over the file's
// characters that tracks strings, comments, nesting and the file fields whose strings Coin opens,
// before Coin3D sees the text. docs/formats.md lists what it refuses.
#include "core/vrml_prescan.h"

#include <fmt/format.h>

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <set>
#include <vector>

#include "core/mesh_io.h"
#include "core/texture_files.h"

namespace headclone {
namespace fs = std::filesystem;

namespace {

// Fields whose strings Coin opens as files while it parses (ImageTexture, Inline, Anchor,
// AudioClip, MovieTexture url; Texture2, Image filename; Texture3 filenames; File name).
const std::set<std::string> kFileFields = {"url", "filename", "filenames", "name"};

std::string Excerpt(const std::string& s) { return s.size() <= 80 ? s : s.substr(0, 77) + "..."; }

// The files whose text cannot be checked (compressed, binary Inventor) or that are neither format.
// (Coin takes a memory buffer without a header for Inventor: the header is checked here.)
Status CheckHeader(const std::string& path, const std::string& t) {
  if (t.size() >= 2 && static_cast<unsigned char>(t[0]) == 0x1f &&
      static_cast<unsigned char>(t[1]) == 0x8b)
    return Status::InputError(path + ": gzip-compressed; decompress it first (gunzip)");
  if (t.rfind("BZh", 0) == 0)
    return Status::InputError(path + ": bzip2-compressed; decompress it first (bunzip2)");
  const std::string first_line = t.substr(0, t.find('\n'));
  if (first_line.rfind("#VRML V", 0) != 0 && first_line.rfind("#Inventor V", 0) != 0)
    return Status::InputError(path + ": not a VRML97 or Open Inventor file (bad header)");
  if (first_line.rfind("#Inventor", 0) == 0 && first_line.find("binary") != std::string::npos)
    return Status::InputError(path + ": a binary Open Inventor file; save it as ASCII");
  return Status::Ok();
}

// A number beyond float range (it needs an exponent or 39 digits), which Coin would read as 0.
Status CheckNumber(const std::string& path, int line, const std::string& word) {
  if ((std::isdigit(static_cast<unsigned char>(word[0])) || word[0] == '-' || word[0] == '+' ||
       word[0] == '.') &&
      (word.size() > 38 || word.find_first_of("eE") != std::string::npos)) {
    char* end = nullptr;
    const double v = std::strtod(word.c_str(), &end);
    if (end == word.c_str() + word.size() &&
        (std::fabs(v) > std::numeric_limits<float>::max() || std::isinf(v))) {
      return Status::InputError(
          fmt::format("{}: line {}: the number {} is beyond the range "
                      "of a float",
                      path, line, Excerpt(word)));
    }
  }
  return Status::Ok();
}

// `s` as a VRML/Inventor string literal.
std::string Quoted(const std::string& s) {
  std::string quoted = "\"";
  for (const char ch : s) {
    if (ch == '"' || ch == '\\') quoted += '\\';
    quoted += ch;
  }
  quoted += '"';
  return quoted;
}

bool IsDelimiter(char c) {
  return std::isspace(static_cast<unsigned char>(c)) || c == '{' || c == '}' || c == '[' ||
         c == ']' || c == '"' || c == ',' || c == '#' || c == '=';
}

// The pass over the text: Run() checks it, ForCoin() is the text Coin parses.
class Prescan {
 public:
  Prescan(const std::string& path, const std::string& text,
          std::map<std::string, std::string>* original_of)
      : path_(path), t_(text), original_of_(original_of) {}

  Status Run() {
    const size_t n = t_.size();
    while (i_ < n) {
      const char c = t_[i_];
      Status s;
      if (c == '\n') {
        ++line_;
        ++i_;
      } else if (c == '#') {
        while (i_ < n && t_[i_] != '\n') ++i_;
      } else if (c == '"') {
        s = String();
      } else if (c == '{' || c == '[') {
        s = Open(c);
      } else if (c == '}' || c == ']') {
        if (depth_ > 0) --depth_;
        if (c == ']' || in_list_) watch_ = in_list_ = false;
        ++i_;
      } else if (std::isspace(static_cast<unsigned char>(c)) || c == ',') {
        ++i_;
      } else if (c == '=') {  // an Inventor field connection (Coin leaks when its parse fails)
        return Status::InputError(fmt::format(
            "{}: line {}: field connections ('=') are not read; remove them", path_, line_));
      } else {
        s = Word();
      }
      if (!s.ok()) return s;
    }
    return Status::Ok();
  }

  // The text with each checked file field's string replaced by its absolute path.
  void ForCoin(std::string* for_coin) const {
    for_coin->clear();
    size_t at = 0;
    for (const Replacement& r : replacements_) {
      for_coin->append(t_, at, r.from - at);
      *for_coin += r.text;
      at = r.to;
    }
    for_coin->append(t_, at, std::string::npos);
  }

 private:
  struct Replacement {
    size_t from, to;
    std::string text;
  };

  // A quoted string from t_[i_] on; an unterminated one ends the pass (Coin's parser reports it).
  Status String() {
    const size_t n = t_.size();
    std::string value;
    const int start_line = line_;
    const size_t from = i_;
    for (++i_; i_ < n && t_[i_] != '"'; ++i_) {
      if (t_[i_] == '\\' && i_ + 1 < n) ++i_;
      if (t_[i_] == '\n') ++line_;
      value += t_[i_];
    }
    if (i_ >= n) return Status::Ok();
    ++i_;
    return FieldValue(value, from, start_line);
  }

  // A { or [: deeper by one; a [ right after a file field opens its list of strings.
  Status Open(char c) {
    if (++depth_ > kMaxVrmlNesting) {
      return Status::InputError(fmt::format(
          "{}: line {}: nested more than {} levels deep ({{ and [), more than headclone reads",
          path_, line_, kMaxVrmlNesting));
    }
    if (c == '[' && watch_) {
      in_list_ = true;
    } else {
      watch_ = in_list_ = false;
    }
    ++i_;
    return Status::Ok();
  }

  // A bare word from t_[i_] on: a number, a file field's name or (after one) its unquoted string.
  Status Word() {
    const size_t b = i_;
    while (i_ < t_.size() && !IsDelimiter(t_[i_])) ++i_;
    const std::string word = t_.substr(b, i_ - b);
    if (Status s = CheckNumber(path_, line_, word); !s.ok()) return s;
    if (watch_) return FieldValue(word, b, line_);  // an unquoted string (Inventor allows them)
    watch_ = kFileFields.count(word) > 0;
    if (watch_) field_ = word;
    return Status::Ok();
  }

  // A string at t_[from, i_) that began on `line`: checked when it is a file field's.
  Status FieldValue(const std::string& value, size_t from, int line) {
    if (!watch_) return Status::Ok();
    if (Status s = CheckReference(value, from, i_, line); !s.ok()) return s;
    if (!in_list_) watch_ = false;
    return Status::Ok();
  }

  // Checks a file field's string at t_[from, to) and has Coin see it as the absolute path it
  // resolves to (Coin tries a name as given, in the working folder, before the model's folder).
  Status CheckReference(const std::string& value, size_t from, size_t to, int line) {
    std::string resolved;
    Status s =
        ResolveFileReference(path_, fmt::format("line {}: {}", line, field_), value, &resolved);
    if (!s.ok()) return s;
    std::error_code e;
    const std::string absolute = fs::absolute(resolved, e).lexically_normal().string();
    replacements_.push_back({from, to, Quoted(absolute)});
    (*original_of_)[absolute] = value;
    return Status::Ok();
  }

  const std::string& path_;
  const std::string& t_;
  std::map<std::string, std::string>* original_of_;
  size_t i_ = 0;
  int depth_ = 0, line_ = 1;
  bool watch_ = false, in_list_ = false;  // after a file field / inside its [ ] list
  std::string field_;
  std::vector<Replacement> replacements_;
};

}  // namespace

Status PrescanVrmlText(const std::string& path, std::string* for_coin,
                       std::map<std::string, std::string>* original_of) {
  std::string t;
  if (Status s = ReadWholeFile(path, uintmax_t{1} << 31, "a VRML file", &t); !s.ok()) return s;
  if (Status s = CheckHeader(path, t); !s.ok()) return s;
  Prescan scan(path, t, original_of);
  if (Status s = scan.Run(); !s.ok()) return s;
  scan.ForCoin(for_coin);
  return Status::Ok();
}

}  // namespace headclone

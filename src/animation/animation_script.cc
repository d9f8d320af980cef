#include "animation/animation_script.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "animation/expressions.h"

namespace headclone {

namespace {
double Ease(const std::string& e, double x) {
  x = std::clamp(x, 0.0, 1.0);
  if (e == "linear") return x;
  if (e == "ease-in") return x * x;
  if (e == "ease-out") return 1 - (1 - x) * (1 - x);
  return x * x * (3 - 2 * x);  // ease-in-out
}
}  // namespace

void AnimationScript::Evaluate(double t, Eigen::VectorXd* w) const {
  if (keys.empty()) return;
  *w = Eigen::VectorXd::Zero(keys[0].pose.size());
  for (const ScriptKey& k : keys) {
    const double end = k.start + k.duration;
    if (t < k.start || t > end) continue;
    const double ramp = std::min(0.3, k.duration / 3);
    const double x = std::min((t - k.start) / ramp, (end - t) / ramp);
    *w += k.intensity * Ease(k.easing, x) * k.pose;
  }
}

Status ParseAnimationScript(const GenericHead& g, const std::string& text, const std::string& what,
                            AnimationScript* out) {
  AnimationScript s;
  std::istringstream in(text);
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (const size_t c = line.find('#'); c != std::string::npos) line.resize(c);
    std::istringstream l(line);
    std::vector<std::string> tok;
    for (std::string t; l >> t;) tok.push_back(t);
    if (tok.empty()) continue;
    auto fail = [&](const std::string& msg) {
      return Status::InputError(what + ":" + std::to_string(line_no) + ": " + msg);
    };
    if (tok.size() < 4 || tok.size() > 5)
      return fail("expected START DURATION TARGET INTENSITY [EASING]");
    ScriptKey k;
    char* end = nullptr;
    k.start = std::strtod(tok[0].c_str(), &end);
    if (*end != 0 || !(k.start >= 0 && k.start < 1e6))
      return fail("START is not a time in seconds");
    k.duration = std::strtod(tok[1].c_str(), &end);
    if (*end != 0 || !(k.duration > 0 && k.duration < 1e6)) return fail("DURATION must be > 0 s");
    k.target = tok[2];
    k.intensity = std::strtod(tok[3].c_str(), &end);
    if (*end != 0 || !std::isfinite(k.intensity)) return fail("INTENSITY is not a number");
    if (tok.size() == 5) k.easing = tok[4];
    if (k.easing != "linear" && k.easing != "ease-in" && k.easing != "ease-out" &&
        k.easing != "ease-in-out")
      return fail("EASING must be linear, ease-in, ease-out or ease-in-out");
    if (!PoseIntensities(g, k.target, &k.pose)) {
      k.pose = Eigen::VectorXd::Zero(g.mpas.size());
      bool found = false;
      for (size_t i = 0; i < g.mpas.size(); ++i)
        if (g.mpas[i].name == k.target) k.pose[i] = 1, found = true;
      if (!found) return fail("'" + k.target + "' is not an expression, viseme or MPA");
    }
    s.length = std::max(s.length, k.start + k.duration);
    s.keys.push_back(std::move(k));
  }
  if (s.keys.empty()) return Status::InputError(what + ": no keys");
  *out = std::move(s);
  return Status::Ok();
}

Status ReadAnimationScript(const GenericHead& g, const std::string& path, AnimationScript* script) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::InputError(path + ": cannot be read");
  std::stringstream ss;
  ss << in.rdbuf();
  return ParseAnimationScript(g, ss.str(), path, script);
}

Eigen::MatrixXd SampleScript(const AnimationScript& script, double fps, int num_mpas) {
  const int frames = std::max(1, static_cast<int>(std::ceil(script.length * fps)) + 1);
  Eigen::MatrixXd out(frames, num_mpas);
  Eigen::VectorXd w;
  for (int f = 0; f < frames; ++f) {
    script.Evaluate(f / fps, &w);
    out.row(f) = w.transpose();
  }
  return out;
}

}  // namespace headclone

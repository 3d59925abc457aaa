#include "tools/ft-emu/wrench_script.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "drivers/ati/ati_error.hpp"

namespace hil::ati {
namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string field;
  while (std::getline(ss, field, ',')) out.push_back(trim(field));
  if (!s.empty() && s.back() == ',') out.emplace_back();
  return out;
}

bool to_double(const std::string& s, double& out) {
  if (s.empty()) return false;
  char* end = nullptr;
  errno = 0;
  out = std::strtod(s.c_str(), &end);
  return errno == 0 && end == s.c_str() + s.size() && std::isfinite(out);
}

}  // namespace

Wrench parse_wrench(const std::string& text) {
  const auto f = split(text);
  if (f.size() != 6)
    throw AtiConfigError("wrench '" + text + "' has " + std::to_string(f.size()) +
                         " values; give fx,fy,fz,tx,ty,tz (N, N·m)");
  Eigen::Matrix<double, 6, 1> v;
  for (int i = 0; i < 6; ++i)
    if (!to_double(f[i], v(i)))
      throw AtiConfigError("wrench '" + text + "': '" + f[i] + "' is not a number");
  return Wrench::from_vector(v);
}

WrenchScript WrenchScript::parse(const std::string& text, const std::string& source) {
  WrenchScript s;
  std::stringstream in(text);
  std::string line;
  int line_no = 0;
  bool first_data_line = true;
  while (std::getline(in, line)) {
    ++line_no;
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    const auto f = split(t);
    double t_s = 0;
    if (first_data_line && !f.empty() && !to_double(f[0], t_s)) {
      first_data_line = false;  // header
      continue;
    }
    first_data_line = false;
    const std::string where = source + ":" + std::to_string(line_no);
    if (f.size() != 7)
      throw AtiConfigError(where + ": " + std::to_string(f.size()) +
                           " columns; expected 7: t_s,fx,fy,fz,tx,ty,tz");
    Point p;
    Eigen::Matrix<double, 6, 1> v;
    for (int i = 0; i < 7; ++i) {
      double x = 0;
      if (!to_double(f[i], x)) throw AtiConfigError(where + ": '" + f[i] + "' is not a number");
      if (i == 0) p.t_s = x;
      else v(i - 1) = x;
    }
    p.wrench = Wrench::from_vector(v);
    if (!s.points_.empty() && !(p.t_s > s.points_.back().t_s))
      throw AtiConfigError(where + ": time " + f[0] + " s does not increase (previous " +
                           std::to_string(s.points_.back().t_s) + " s)");
    s.points_.push_back(p);
  }
  if (s.points_.empty()) throw AtiConfigError(source + ": no data rows (t_s,fx,fy,fz,tx,ty,tz)");
  return s;
}

WrenchScript WrenchScript::load(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw AtiConfigError("cannot open wrench script '" + path + "'");
  std::stringstream ss;
  ss << f.rdbuf();
  return parse(ss.str(), path);
}

WrenchScript WrenchScript::constant(const Wrench& w) {
  WrenchScript s;
  s.points_.push_back({0.0, w});
  return s;
}

Wrench WrenchScript::at(double t_s) const {
  const auto& p = points_;
  if (t_s <= p.front().t_s) return p.front().wrench;
  if (t_s >= p.back().t_s) return p.back().wrench;
  std::size_t lo = 0, hi = p.size() - 1;  // p[lo].t <= t < p[hi].t
  while (hi - lo > 1) {
    const std::size_t mid = (lo + hi) / 2;
    (p[mid].t_s <= t_s ? lo : hi) = mid;
  }
  const double a = (t_s - p[lo].t_s) / (p[hi].t_s - p[lo].t_s);
  return Wrench::from_vector((1.0 - a) * p[lo].wrench.as_vector() + a * p[hi].wrench.as_vector());
}

}  // namespace hil::ati

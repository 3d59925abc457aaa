#include "hil/runner/elastic_gain_tools.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "control/control_error.hpp"

namespace hil::runner {
namespace {

using hil::control::Complex;
using hil::control::ConfigError;
using hil::control::CuttingMotion;
using hil::control::Matrix2;
using hil::control::Matrix8;
using hil::control::Vector2;
using hil::controller::ElasticCellConfig;

constexpr double kPi = 3.14159265358979323846;

double deg(double rad) { return rad * 180.0 / kPi; }

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

std::string pair_text(const Vector2& v) { return "[" + fmt("%g", v[0]) + ", " + fmt("%g", v[1]) + "]"; }

std::string complex_text(const Complex& c) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.4g %c %.4gi", c.real(), c.imag() < 0 ? '-' : '+', std::abs(c.imag()));
  return buf;
}

/// B̄⁻¹K̄ at the path's start (A's eigenvalues do not depend on it).
Matrix2 coupling_at_start(const ElasticCellConfig& cfg) {
  const hil::control::ElasticArmModel model(cfg.law.model);
  Vector2 q;
  if (!model.kinematics().inverse(cfg.law.path_start_m, hil::control::Elbow::kPositive, q))
    throw ConfigError("trajectory.path_start_m is out of the arm's reach");
  return hil::control::coupling_matrix(model, q);
}

/// The eigenvalues of a 4x4 block, by real part descending.
std::array<Complex, 4> block_eigenvalues(const Eigen::Matrix4d& m) {
  const Eigen::EigenSolver<Eigen::Matrix4d> es(m, false);
  std::array<Complex, 4> e;
  for (int i = 0; i < 4; ++i) e[static_cast<std::size_t>(i)] = es.eigenvalues()[i];
  std::sort(e.begin(), e.end(), [](const Complex& a, const Complex& b) {
    return a.real() > b.real() || (a.real() == b.real() && a.imag() > b.imag());
  });
  return e;
}

MotionEigenvalues worst_for(const ElasticCellConfig& cfg, CuttingMotion motion, const Matrix2& coupling) {
  MotionEigenvalues out;
  out.motion = motion;
  out.max_real_part = -INFINITY;
  const auto& imp = cfg.law.impedance;
  const auto& rot = cfg.law.rotor;
  for (int k = 0; k < kGainBetaSteps; ++k) {
    const double beta = 2.0 * kPi * k / kGainBetaSteps;  // as check_gain_preconditions
    const Matrix8 A = hil::control::closed_loop_matrix(
        imp, rot, hil::control::cutting_matrix(cfg.process, cfg.process.depth_max_m, beta, motion), coupling);
    const auto a1 = block_eigenvalues(A.block<4, 4>(0, 0));  // A is block upper triangular
    const auto a2 = block_eigenvalues(A.block<4, 4>(4, 4));
    const double worst = std::max(a1[0].real(), a2[0].real());
    // Strictly worse only (beyond rounding): with equal gains of the two
    // axes every β gives the same eigenvalues, and β = 0 is reported.
    if (!(worst > out.max_real_part + 1e-9 * (1.0 + std::abs(worst)))) continue;
    out.max_real_part = worst;
    out.beta_rad = beta;
    for (std::size_t i = 0; i < 4; ++i) {
      out.eigenvalues[i] = a1[i];
      out.impedance[i] = true;
      out.eigenvalues[4 + i] = a2[i];
      out.impedance[4 + i] = false;
    }
  }
  return out;
}

bool all_ok(const hil::control::PreconditionReport& r, const char* equation) {
  for (const auto& c : r.checks)
    if (std::string(c.equation) == equation && !c.ok) return false;
  return true;
}

}  // namespace

GainTable compute_gain_table(const ElasticCellConfig& cfg) {
  const Matrix2 coupling = coupling_at_start(cfg);
  GainTable t;
  t.report = hil::control::check_gain_preconditions(cfg.law.impedance, cfg.law.rotor, cfg.process, coupling,
                                                    kGainBetaSteps);
  t.motions[0] = worst_for(cfg, CuttingMotion::kConcordant, coupling);
  t.motions[1] = worst_for(cfg, CuttingMotion::kDiscordant, coupling);
  t.damping_threshold_n_s_m = cfg.process.c_a_n_s_m2 * cfg.process.depth_max_m * std::cos(cfg.process.alpha_rad);
  return t;
}

std::string gain_table_text(const ElasticCellConfig& cfg, const GainTable& t) {
  const auto& imp = cfg.law.impedance;
  const auto& rot = cfg.law.rotor;
  const auto& p = cfg.process;
  char line[256];
  std::ostringstream o;
  o << "elastic2link gains ("
    << (cfg.law.mode == hil::control::ElasticLawMode::kElastic ? "I.C." : "I.C.R.M.") << "): B_m = "
    << pair_text(imp.b_m_kg) << " kg, D_m = " << pair_text(imp.d_m_n_s_m) << " N·s/m, K_m = "
    << pair_text(imp.k_m_n_m) << " N/m, K_D = " << pair_text(rot.k_d_1_s) << " 1/s, K_P = "
    << pair_text(rot.k_p_1_s2) << " 1/s²\n";
  std::snprintf(line, sizeof line,
                "process: c_A = %.5g N·s/m², alpha = %.1f deg, worst depth = %.2f mm, feed = %.1f mm/s "
                "(the scenario's motion: %s)\n",
                p.c_a_n_s_m2, deg(p.alpha_rad), p.depth_max_m * 1e3, cfg.law.cruise_speed_m_s * 1e3,
                hil::control::to_string(cfg.movement));
  o << line;
  std::snprintf(line, sizeof line,
                "task: F_d = %.1f N, F_td = %.1f N, F_nd = %.1f N (Eq. 42); c_A * depth * feed = %.1f N (Eq. 41)\n",
                cfg.f_d_n, cfg.f_td_n, cfg.f_nd_n, p.c_a_n_s_m2 * p.depth_max_m * cfg.law.cruise_speed_m_s);
  o << line;
  std::snprintf(line, sizeof line, "Eq. 37-38 need D_m > c_A * depth * cos(alpha) = %.1f N·s/m on each axis\n",
                t.damping_threshold_n_s_m);
  o << line;
  o << "eigenvalues of A (Eq. 30-31) at the worst depth, each motion at its worst feed direction beta\n"
       "(A1: impedance with the process, Eq. 33-38; A2: rotor loops, Eq. 32):\n";
  std::snprintf(line, sizeof line, "%-11s %9s %-5s %12s %12s\n", "motion", "beta_deg", "block", "re_1_s", "im_1_s");
  o << line;
  for (const auto& m : t.motions)
    for (std::size_t i = 0; i < 8; ++i) {
      std::snprintf(line, sizeof line, "%-11s %9.1f %-5s %12.5g %12.5g\n", hil::control::to_string(m.motion),
                    deg(m.beta_rad), m.impedance[i] ? "A1" : "A2", m.eigenvalues[i].real(), m.eigenvalues[i].imag());
      o << line;
    }
  o << "closed forms (Eq. 37: x axis; Eq. 38: y axis):\n";
  std::snprintf(line, sizeof line, "%-6s %-11s %9s %-24s %-24s %s\n", "check", "motion", "beta_deg", "lambda_1",
                "lambda_2", "ok");
  o << line;
  for (const auto& c : t.report.checks) {
    std::snprintf(line, sizeof line, "%-6s %-11s %9.1f %-24s %-24s %s\n", c.equation,
                  hil::control::to_string(c.motion), deg(c.beta_rad), complex_text(c.lambda[0]).c_str(),
                  complex_text(c.lambda[1]).c_str(), c.ok ? "yes" : "no");
    o << line;
  }
  o << t.report.verdict() << "\n";
  return o.str();
}

// ---- the map -------------------------------------------------------------

const std::vector<std::string>& gain_map_keys() {
  static const std::vector<std::string> keys = {"b_m",   "b_m_x", "b_m_y", "d_m",         "d_m_x",
                                                "d_m_y", "k_m",   "k_m_x", "k_m_y",       "k_d",
                                                "k_p",   "depth_max_m", "cutting_coefficient", "alpha_deg"};
  return keys;
}

ElasticCellConfig with_gain(ElasticCellConfig c, const std::string& key, double v) {
  auto& imp = c.law.impedance;
  auto set = [&](Vector2& g, int axis) {
    if (axis < 0) g.setConstant(v);
    else g[axis] = v;
  };
  if (key == "b_m") set(imp.b_m_kg, -1);
  else if (key == "b_m_x") set(imp.b_m_kg, 0);
  else if (key == "b_m_y") set(imp.b_m_kg, 1);
  else if (key == "d_m") set(imp.d_m_n_s_m, -1);
  else if (key == "d_m_x") set(imp.d_m_n_s_m, 0);
  else if (key == "d_m_y") set(imp.d_m_n_s_m, 1);
  else if (key == "k_m") set(imp.k_m_n_m, -1);
  else if (key == "k_m_x") set(imp.k_m_n_m, 0);
  else if (key == "k_m_y") set(imp.k_m_n_m, 1);
  else if (key == "k_d") set(c.law.rotor.k_d_1_s, -1);
  else if (key == "k_p") set(c.law.rotor.k_p_1_s2, -1);
  else if (key == "depth_max_m") c.process.depth_max_m = v;
  else if (key == "cutting_coefficient") c.process.c_a_n_s_m2 = v;
  else if (key == "alpha_deg") c.process.alpha_rad = v * kPi / 180.0;
  else {
    std::string known;
    for (const auto& k : gain_map_keys()) known += " " + k;
    throw ConfigError("map key \"" + key + "\" is not one of:" + known);
  }
  return c;
}

GainMap compute_gain_map(const ElasticCellConfig& cfg, const GainMapOptions& opt) {
  for (const GainAxis* a : {&opt.x, &opt.y}) {
    with_gain(cfg, a->key, 1.0);  // the key is known
    if (a->steps < 2 || a->steps > 1000)
      throw ConfigError("map " + a->key + ": steps = " + std::to_string(a->steps) + " must be in [2, 1000]");
    if (!(std::isfinite(a->min) && std::isfinite(a->max) && a->min < a->max))
      throw ConfigError("map " + a->key + ": the range " + fmt("%g", a->min) + ".." + fmt("%g", a->max) +
                        " must be finite with min < max");
  }
  if (opt.x.key == opt.y.key) throw ConfigError("map: --map-x and --map-y are both " + opt.x.key);
  const Matrix2 coupling = coupling_at_start(cfg);
  GainMap map;
  map.options = opt;
  auto value = [](const GainAxis& a, int i) { return a.min + (a.max - a.min) * i / (a.steps - 1); };
  for (int j = 0; j < opt.y.steps; ++j)
    for (int i = 0; i < opt.x.steps; ++i) {
      GainMapCell cell;
      cell.x = value(opt.x, i);
      cell.y = value(opt.y, j);
      const auto c = with_gain(with_gain(cfg, opt.x.key, cell.x), opt.y.key, cell.y);
      const auto r = hil::control::check_gain_preconditions(c.law.impedance, c.law.rotor, c.process, coupling,
                                                            kGainBetaSteps);
      cell.stable = r.stable;
      cell.eq37_ok = all_ok(r, "Eq. 37");
      cell.eq38_ok = all_ok(r, "Eq. 38");
      cell.max_real_part = r.max_real_part;
      cell.worst_motion = r.worst_motion;
      map.stable_cells += cell.stable;
      map.cells.push_back(cell);
    }
  return map;
}

std::string gain_map_csv(const GainMap& map) {
  std::ostringstream o;
  o << map.options.x.key << "," << map.options.y.key << ",stable,eq37_ok,eq38_ok,max_real_part_1_s,worst_motion\n";
  char line[160];
  for (const auto& c : map.cells) {
    std::snprintf(line, sizeof line, "%.10g,%.10g,%d,%d,%d,%.6g,%s\n", c.x, c.y, c.stable ? 1 : 0,
                  c.eq37_ok ? 1 : 0, c.eq38_ok ? 1 : 0, c.max_real_part, hil::control::to_string(c.worst_motion));
    o << line;
  }
  return o.str();
}

// ---- hil run -------------------------------------------------------------

std::string gain_refusal(const ElasticCellConfig& cfg, const std::string& source) {
  const GainTable t = compute_gain_table(cfg);
  const auto& r = t.report;
  if (r.stable) return "";
  const auto& d = cfg.law.impedance.d_m_n_s_m;
  std::ostringstream o;
  o << source << ": the gains violate the preconditions of Barasuol et al. (Sec. 5) at the worst depth "
    << fmt("%.2f", cfg.process.depth_max_m * 1e3) << " mm: eigenvalue " << complex_text(r.worst_eigenvalue)
    << " 1/s of A (Eq. 30-31; " << hil::control::to_string(r.worst_motion) << " motion, beta = "
    << fmt("%.1f", deg(r.worst_beta_rad)) << " deg) has real part " << fmt("%.4g", r.max_real_part) << " >= 0";
  bool closed_form_failed = false;
  for (const auto& c : r.checks) {
    if (c.ok) continue;
    closed_form_failed = true;
    const int axis = std::string(c.equation) == "Eq. 37" ? 0 : 1;
    o << "; " << c.equation << " (" << (axis == 0 ? "x" : "y") << ", " << hil::control::to_string(c.motion)
      << ", beta = " << fmt("%.1f", deg(c.beta_rad)) << " deg) violated: lambda = " << complex_text(c.lambda[0])
      << ", " << complex_text(c.lambda[1]) << " 1/s (it needs D_m," << (axis == 0 ? "x" : "y") << " = "
      << fmt("%g", d[axis]) << " > c_A * depth * cos(alpha) = " << fmt("%.1f", t.damping_threshold_n_s_m)
      << " N·s/m)";
  }
  if (closed_form_failed)
    o << ". Fix: raise controller.d_m_n_s_m (now " << pair_text(d) << ") above "
      << fmt("%.1f", t.damping_threshold_n_s_m) << " N·s/m on each axis (the paper: stability is set by D_m)";
  else
    o << ". Eq. 37-38 hold, but A is unstable at another feed direction (unequal gains of the two axes): raise "
         "the smaller of controller.d_m_n_s_m (now "
      << pair_text(d) << ") or make the axes' gains equal";
  o << ", or lower the worst depth controller.depth_max_m; `hil gains " << source
    << "` shows the eigenvalues. Pass --force to run anyway (the run then shows what goes wrong).";
  return o.str();
}

}  // namespace hil::runner

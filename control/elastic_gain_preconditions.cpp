#include "control/elastic_gain_preconditions.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <cmath>
#include <cstdio>
#include <string>

#include "control/control_error.hpp"

namespace hil::control {
namespace {

constexpr double kPi = 3.14159265358979323846;

void require_positive(const std::string& name, double v) {
  if (!(std::isfinite(v) && v > 0.0)) throw ConfigError(name + " = " + std::to_string(v) + " must be finite and > 0");
}

void require_positive2(const char* owner, const char* name, const Vector2& v) {
  for (int i = 0; i < 2; ++i) require_positive(std::string(owner) + "." + name + "[" + std::to_string(i) + "]", v[i]);
}

/// The roots of B s² + D s + K (Eq. 32–38 are this with the matching B, D, K).
std::array<Complex, 2> quadratic_roots(double b, double d, double k) {
  const Complex disc = std::sqrt(Complex(d * d - 4.0 * b * k, 0.0));
  return {(-d + disc) / (2.0 * b), (-d - disc) / (2.0 * b)};
}

std::string complex_text(const Complex& c) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.4g %c %.4gi", c.real(), c.imag() < 0 ? '-' : '+', std::abs(c.imag()));
  return buf;
}

/// Eq. 37 (x, β = −α, π − α) and Eq. 38 (y, β = π/2 − α, 3π/2 − α), both motions.
std::vector<PreconditionCheck> closed_form_checks(const ImpedanceGains& g, const CuttingProcess& p) {
  std::vector<PreconditionCheck> out;
  const double a = p.alpha_rad;
  for (CuttingMotion m : {CuttingMotion::kConcordant, CuttingMotion::kDiscordant})
    for (int axis = 0; axis < 2; ++axis)
      for (double beta : {axis == 0 ? -a : 0.5 * kPi - a, axis == 0 ? kPi - a : 1.5 * kPi - a}) {
        const double c = cutting_matrix(p, p.depth_max_m, beta, m)(axis, axis);
        PreconditionCheck ck;
        ck.equation = axis == 0 ? "Eq. 37" : "Eq. 38";
        ck.motion = m;
        ck.beta_rad = beta;
        ck.lambda = quadratic_roots(g.b_m_kg[axis], g.d_m_n_s_m[axis] + c, g.k_m_n_m[axis]);
        ck.ok = ck.lambda[0].real() < 0.0 && ck.lambda[1].real() < 0.0;
        out.push_back(ck);
      }
  return out;
}

}  // namespace

const char* to_string(CuttingMotion motion) noexcept {
  return motion == CuttingMotion::kConcordant ? "concordant" : "discordant";
}

void CuttingProcess::validate() const {
  require_positive("CuttingProcess.c_a_n_s_m2", c_a_n_s_m2);
  require_positive("CuttingProcess.depth_max_m", depth_max_m);
  if (!(std::isfinite(alpha_rad) && alpha_rad >= 0.0 && alpha_rad <= 0.5 * kPi))
    throw ConfigError("CuttingProcess.alpha_rad = " + std::to_string(alpha_rad) + " must be in [0, pi/2]");
}

void ImpedanceGains::validate() const {
  require_positive2("ImpedanceGains", "b_m_kg", b_m_kg);
  require_positive2("ImpedanceGains", "d_m_n_s_m", d_m_n_s_m);
  require_positive2("ImpedanceGains", "k_m_n_m", k_m_n_m);
}

void RotorGains::validate() const {
  require_positive2("RotorGains", "k_d_1_s", k_d_1_s);
  require_positive2("RotorGains", "k_p_1_s2", k_p_1_s2);
}

Matrix2 cutting_matrix(const CuttingProcess& p, double depth_m, double beta, CuttingMotion motion) noexcept {
  const double f_c = (motion == CuttingMotion::kConcordant ? 1.0 : -1.0) * p.c_a_n_s_m2 * depth_m;  // Eq. 19
  const Vector2 a(std::cos(p.alpha_rad + beta), std::sin(p.alpha_rad + beta)), b(std::cos(beta), std::sin(beta));
  return f_c * a * b.transpose();  // Eq. 22 (−) / 23 (+)
}

Matrix2 coupling_matrix(const ElasticArmModel& model, const Vector2& q1) noexcept {
  // B̄⁻¹K̄ = (J_A⁻ᵀ B J_A⁻¹)⁻¹ J_A⁻ᵀ K = J_A B⁻¹ K.
  return model.kinematics().jacobian(q1) * model.link_inertia(q1).lu().solve(model.stiffness());
}

Matrix8 closed_loop_matrix(const ImpedanceGains& g, const RotorGains& r, const Matrix2& c_a,
                           const Matrix2& coupling) noexcept {
  const Matrix2 B_inv = g.b_m_kg.cwiseInverse().asDiagonal();
  Matrix8 A = Matrix8::Zero();
  A.block<2, 2>(0, 0) = -B_inv * (Matrix2(g.d_m_n_s_m.asDiagonal()) + c_a);  // Eq. 30, A1
  A.block<2, 2>(0, 2) = -B_inv * Matrix2(g.k_m_n_m.asDiagonal());
  A.block<2, 2>(0, 6) = coupling;                                              // A12
  A.block<2, 2>(2, 0) = Matrix2::Identity();
  A.block<2, 2>(4, 4) = -Matrix2(r.k_d_1_s.asDiagonal());                      // A2
  A.block<2, 2>(4, 6) = -Matrix2(r.k_p_1_s2.asDiagonal());
  A.block<2, 2>(6, 4) = Matrix2::Identity();
  return A;
}

PreconditionReport check_gain_preconditions(const ImpedanceGains& g, const RotorGains& r, const CuttingProcess& p,
                                            const Matrix2& coupling, int beta_steps) {
  g.validate();
  r.validate();
  p.validate();
  if (beta_steps < 4) throw ConfigError("beta_steps = " + std::to_string(beta_steps) + " must be >= 4");
  PreconditionReport rep;
  rep.max_real_part = -INFINITY;
  for (CuttingMotion m : {CuttingMotion::kConcordant, CuttingMotion::kDiscordant})
    for (int k = 0; k < beta_steps; ++k) {
      const double beta = 2.0 * kPi * k / beta_steps;
      const Matrix8 A = closed_loop_matrix(g, r, cutting_matrix(p, p.depth_max_m, beta, m), coupling);
      const Eigen::EigenSolver<Matrix8> es(A, false);
      for (int i = 0; i < 8; ++i) {
        const Complex l = es.eigenvalues()[i];
        if (l.real() <= rep.max_real_part) continue;
        rep.max_real_part = l.real();
        rep.worst_eigenvalue = l;
        rep.worst_motion = m;
        rep.worst_beta_rad = beta;
      }
      ++rep.cases;
    }
  for (int j = 0; j < 2; ++j) {
    const auto pair = quadratic_roots(1.0, r.k_d_1_s[j], r.k_p_1_s2[j]);  // Eq. 32
    rep.rotor_eigenvalues[2 * j] = pair[0];
    rep.rotor_eigenvalues[2 * j + 1] = pair[1];
  }
  rep.checks = closed_form_checks(g, p);
  rep.stable = rep.max_real_part < 0.0;
  for (const auto& c : rep.checks) rep.stable = rep.stable && c.ok;
  return rep;
}

std::string PreconditionReport::verdict() const {
  char buf[256];
  std::snprintf(buf, sizeof buf, "stable: %s (max real part %.4g 1/s: eigenvalue %s, %s motion, beta = %.1f deg)",
                stable ? "yes" : "no", max_real_part, complex_text(worst_eigenvalue).c_str(), to_string(worst_motion),
                worst_beta_rad * 180.0 / kPi);
  std::string s = buf;
  for (const auto& c : checks)
    if (!c.ok) {
      std::snprintf(buf, sizeof buf, "; %s violated (%s, beta = %.1f deg): lambda = %s, %s", c.equation,
                    to_string(c.motion), c.beta_rad * 180.0 / kPi, complex_text(c.lambda[0]).c_str(),
                    complex_text(c.lambda[1]).c_str());
      s += buf;
    }
  return s;
}

}  // namespace hil::control

#pragma once
// Gain preconditions of Barasuol et al. (Sec. 4–5): the simplified cutting
// force model and the eigenvalues of the closed loop's matrix A.
//   f_c(δ) = c_A δ                                                (Eq. 19, 41)
//   C_A±(δ, β) = ±f_c(δ) [cos(α+β); sin(α+β)] [cos β, sin β]       (Eq. 22–23)
//     (+: concordant, −: discordant; β the feed direction in W)
//   A = [[−B_m⁻¹(D_m + C_A), −B_m⁻¹K_m, 0, B̄⁻¹K̄],
//        [I, 0, 0, 0], [0, 0, −K_D, −K_P], [0, 0, I, 0]]          (Eq. 30–31)
// on ρ = (x̃̇, x̃, z̃̇, z̃). A is block upper triangular: its eigenvalues are
// those of A1 (the Cartesian impedance with the process, Eq. 33–38) and of
// A2 (the rotor loops, Eq. 32), whatever the coupling B̄⁻¹K̄ = J_A B⁻¹ K.
// check_gain_preconditions evaluates A at the worst cutting depth δ̄ for
// both motions over a sweep of β, plus the closed forms of Eq. 37–38 at the
// paper's four directions (β = −α, π − α along x; π/2 − α, 3π/2 − α along y).

#include <array>
#include <complex>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "control/elastic_arm_model.hpp"
#include "control/types.hpp"

namespace hil::control {

enum class CuttingMotion { kConcordant, kDiscordant };
const char* to_string(CuttingMotion motion) noexcept;

/// The process of Sec. 4 / 6.1 (defaults: the paper's task).
struct CuttingProcess {
  double c_a_n_s_m2 = 2.2222e5;                ///< c_A = b u / w (Eq. 41)
  double alpha_rad = 30.0 * 3.14159265358979323846 / 180.0;  ///< α of Eq. 21
  double depth_max_m = 0.009;                  ///< δ̄, the worst cutting depth (Eq. 40: 10 mm − 1 mm)
  void validate() const;                       ///< throws ConfigError naming the value
};

/// Impedance gains of Eq. 11, 27 (defaults: Table 5).
struct ImpedanceGains {
  Vector2 b_m_kg = Vector2(10.0, 10.0);
  Vector2 d_m_n_s_m = Vector2(2500.0, 2500.0);
  Vector2 k_m_n_m = Vector2(20000.0, 20000.0);
  void validate() const;
};

/// Rotor loop gains of Eq. 15–16 (defaults: Table 4 with K_D and K_P
/// swapped, the critically damped pairing; docs/elastic.md).
struct RotorGains {
  Vector2 k_d_1_s = Vector2(400.0, 400.0);
  Vector2 k_p_1_s2 = Vector2(40000.0, 40000.0);
  void validate() const;
};

using Matrix8 = Eigen::Matrix<double, 8, 8>;
using Complex = std::complex<double>;

/// C_A±(δ, β) of Eq. 22–23 [N·s/m]. Cycle-safe.
Matrix2 cutting_matrix(const CuttingProcess& process, double depth_m, double beta_rad, CuttingMotion motion) noexcept;
/// B̄⁻¹K̄ = J_A B⁻¹ K at q1 [1/s²·m/rad]. Cycle-safe.
Matrix2 coupling_matrix(const ElasticArmModel& model, const Vector2& q1_rad) noexcept;
/// A of Eq. 30. Cycle-safe.
Matrix8 closed_loop_matrix(const ImpedanceGains& imp, const RotorGains& rotor, const Matrix2& c_a,
                           const Matrix2& coupling) noexcept;

/// One closed form of Eq. 37 (x) or 38 (y): the pair λ and whether both have a negative real part.
struct PreconditionCheck {
  const char* equation = "";  ///< "Eq. 37" or "Eq. 38"
  CuttingMotion motion = CuttingMotion::kConcordant;
  double beta_rad = 0.0;
  std::array<Complex, 2> lambda{};
  bool ok = false;
};

struct PreconditionReport {
  std::vector<PreconditionCheck> checks;  ///< Eq. 37–38 at the four directions, both motions
  std::array<Complex, 4> rotor_eigenvalues{};  ///< Eq. 32 (joint 1 pair, joint 2 pair)
  bool stable = false;            ///< every eigenvalue of A (sweep) and every check has Re < 0
  double max_real_part = 0.0;     ///< over the sweep of A
  Complex worst_eigenvalue{};     ///< the eigenvalue with that real part
  CuttingMotion worst_motion = CuttingMotion::kConcordant;
  double worst_beta_rad = 0.0;
  int cases = 0;                  ///< (motion, β) cases of A evaluated
  /// "stable: yes|no (max real part X)" with the worst eigenvalue, its
  /// motion and β, and the failed checks. Setup path.
  std::string verdict() const;
};

/// A's eigenvalues at δ̄ for both motions and beta_steps directions in
/// [0, 2π), and Eq. 37–38. Throws ConfigError on bad gains. Setup path.
PreconditionReport check_gain_preconditions(const ImpedanceGains& imp, const RotorGains& rotor,
                                            const CuttingProcess& process, const Matrix2& coupling,
                                            int beta_steps = 72);

}  // namespace hil::control

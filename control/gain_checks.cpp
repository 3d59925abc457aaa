#include "control/gain_checks.hpp"

#include <cmath>
#include <sstream>

#include <Eigen/Cholesky>

#include "control/control_error.hpp"

namespace hil::control::detail {

void require_spd(const char* name, const Eigen::MatrixXd& m) {
  bool ok = m.allFinite() && m.rows() == m.cols();
  if (ok) ok = (m - m.transpose()).norm() <= 1e-9 * (1.0 + m.norm());
  if (ok) {
    Eigen::LLT<Eigen::MatrixXd> llt(m);
    ok = llt.info() == Eigen::Success;
  }
  if (!ok) {
    std::ostringstream os;
    Eigen::IOFormat fmt(Eigen::StreamPrecision, Eigen::DontAlignCols, ", ", "; ", "", "", "[",
                        "]");
    os << name << " = " << m.format(fmt)
       << " is invalid: it must be a finite symmetric positive definite matrix "
          "(e.g. a diagonal with positive entries)";
    throw ConfigError(os.str());
  }
}

void require_positive(const char* name, double value, const char* unit, bool allow_zero) {
  const bool ok = std::isfinite(value) && (allow_zero ? value >= 0.0 : value > 0.0);
  if (!ok) {
    std::ostringstream os;
    os << name << " = " << value << " " << unit << " is invalid: it must be finite and "
       << (allow_zero ? ">= 0" : "> 0");
    throw ConfigError(os.str());
  }
}

}  // namespace hil::control::detail

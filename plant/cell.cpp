#include "plant/cell.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

#include "plant/robot_catalog.hpp"
#include "plant/plant_error.hpp"

namespace hil::plant {
namespace {

std::uint64_t steps_in(double T, double h) { return static_cast<std::uint64_t>(std::llround(T / h)); }

}  // namespace

MaterialProfile Cell::make_profile(const ProcessConfig& p) {
  if (!p.profile_m.empty()) return MaterialProfile(p.profile_x0_m, p.resolution_m, p.profile_m, p.removal);
  // Chamfer removal grinds the edge itself: its cells cover the allowance
  // range even with no stock (allowance_m = 0, validate() checks the range).
  if (p.removal == RemovalModel::kGrindingEnergy) {
    const auto n = static_cast<std::size_t>(
        std::max<long long>(1, std::llround((p.allowance_x_end_m - p.allowance_x_start_m) / p.resolution_m)));
    return MaterialProfile(p.allowance_x_start_m, p.resolution_m, std::vector<double>(n, p.allowance_m), p.removal);
  }
  if (p.allowance_m > 0.0) {
    const auto n = static_cast<std::size_t>(
        std::max<long long>(1, std::llround((p.allowance_x_end_m - p.allowance_x_start_m) / p.resolution_m)));
    return MaterialProfile(p.allowance_x_start_m, p.resolution_m, std::vector<double>(n, p.allowance_m));
  }
  return MaterialProfile(p.allowance_x_start_m, p.resolution_m, {});
}

std::vector<DrivePhysics> Cell::make_drives(const PlantConfig& c) {
  std::vector<DrivePhysics> d;
  for (std::size_t j = 0; j < c.devices.list.drives.size(); ++j) d.emplace_back(c.devices.drive_params(j));
  return d;
}

Cell::Cell(const PlantConfig& config)
    : config_((config.validate(), config)),
      contact_(config.contact_law()),
      profile_(make_profile(config.process)),
      drives_(make_drives(config)),
      sensor_(config.devices.sensor),
      drive_samples_(drives_.size()),
      load_samples_(drives_.size()),
      tau_applied_(drives_.size(), 0.0) {
  robot_ = make_robot(ode_.world(), config_.robot);
  robot_->set_joint_state(config_.robot.q0_rad, config_.robot.qd0_rad_s);
  const double h = config_.sim.step_s;
  sensor_every_ = steps_in(config_.devices.sensor.sample_period_s, h);
  truth_every_ = steps_in(config_.sim.truth_period_s, h);
  kw_ = config_.workpiece.workpiece_stiffness_n_per_m();
  kt_ = config_.tool.stiffness_n_per_m;
  const auto& wp = config_.workpiece;
  const auto n = wp.unit_normal(), t = wp.feed_direction(), s0 = wp.true_surface_point_m();
  n_W_ = Eigen::Vector3d(n[0], n[1], 0.0);
  t_W_ = Eigen::Vector3d(t[0], t[1], 0.0);
  s0_W_ = Eigen::Vector3d(s0[0], s0[1], 0.0);
  for (std::size_t j = 0; j < drives_.size(); ++j) drives_[j].prime(robot_->joint_positions()[j]);
  sample_drives(config_.sim.period_s);
  sensor_.take_sample();
}

Cell::~Cell() = default;

void Cell::set_torque_commands(std::span<const double> tau_nm) noexcept {
  for (std::size_t j = 0; j < drives_.size(); ++j) drives_[j].command(j < tau_nm.size() ? tau_nm[j] : 0.0);
}

double Cell::penetration_m() const noexcept {
  const ToolState ts = robot_->tool_state();
  return config_.tool.radius_m - (ts.p_WT_W - s0_W_).dot(n_W_);
}

AdvanceStatus Cell::advance_period(double period_s) noexcept {
  const double h = config_.sim.step_s;
  const double n = period_s / h;
  if (!(n >= 1.0) || std::abs(n - std::round(n)) > 1e-6 * n) return AdvanceStatus::kBadPeriod;
  advance_steps(static_cast<std::uint64_t>(std::llround(n)));
  sample_drives(period_s);
  return AdvanceStatus::kOk;
}

void Cell::advance_steps(std::uint64_t n) noexcept {
  for (std::uint64_t i = 0; i < n; ++i) base_step();
}

void Cell::sample_drives(double period_s) noexcept {
  const auto q = robot_->joint_positions();
  for (std::size_t j = 0; j < drives_.size(); ++j) drive_samples_[j] = drives_[j].sample(q[j], period_s);
  // The load-side encoders read the joints after the reduction and the
  // spring at the same instant (the true rates: the drive differentiates
  // its own counts; docs/elastic.md).
  const auto q_load = robot_->load_positions(), qd_load = robot_->load_velocities();
  for (std::size_t j = 0; j < load_samples_.size() && j < q_load.size(); ++j)
    load_samples_[j] = {q_load[j], qd_load[j]};
}

void Cell::base_step() noexcept {
  const double h = config_.sim.step_s;
  for (std::size_t j = 0; j < drives_.size(); ++j) tau_applied_[j] = drives_[j].step(h);
  robot_->set_joint_torques(tau_applied_);
  const ToolState ts = robot_->tool_state();
  const double x = penetration_m();
  const double xdot = -ts.v_WT_W.dot(n_W_);
  const int n = contact_.needs_fine_steps(x, xdot, h) ? config_.sim.impact_substeps : 1;
  for (int i = 0; i < n; ++i) sub_step(h / n);
  ++steps_;
  if (steps_ % sensor_every_ == 0) {
    sensor_.take_sample();
    win_max_sensor_fn_ = std::max(win_max_sensor_fn_, sensor_output_normal_force_n());
  }
  if (steps_ % truth_every_ == 0) emit_truth();
}

void Cell::sub_step(double h) noexcept {
  const ToolState ts = robot_->tool_state();
  const double r = config_.tool.radius_m;
  const auto& wp = config_.workpiece;
  double x = penetration_m();
  const double xdot = -ts.v_WT_W.dot(n_W_);
  const double s = ts.p_WT_W.dot(t_W_);  // edge coordinate along t (x for the Pagilla edge)
  const bool on_edge = s >= wp.x_min_m && s <= wp.x_max_m;
  const double m = robot_->tool_effective_mass_kg(n_W_);
  const SoftContact sc = contact_.update(on_edge ? x : std::min(x, -1.0), xdot, m, h);
  const Eigen::Vector3d p_contact = ts.p_WT_W - n_W_ * r;  // the tool's point nearest the surface
  dJointID joint = nullptr;
  if (sc.active) {
    dContact c{};
    c.surface.mode = dContactSoftERP | dContactSoftCFM | dContactApprox1 | dContactFDir1 | dContactMu2;
    c.surface.mu = config_.tool.kind == ToolKind::kProbe ? wp.friction_mu : 0.0;
    c.surface.mu2 = 0.0;
    c.surface.soft_erp = sc.erp;
    c.surface.soft_cfm = sc.cfm;
    c.geom.pos[0] = p_contact.x();
    c.geom.pos[1] = p_contact.y();
    c.geom.pos[2] = p_contact.z();
    c.geom.normal[0] = n_W_.x();  // points into body 1 (the tool)
    c.geom.normal[1] = n_W_.y();
    c.geom.normal[2] = n_W_.z();
    c.geom.depth = sc.depth_m;
    c.fdir1[0] = t_W_.x();
    c.fdir1[1] = t_W_.y();
    c.fdir1[2] = t_W_.z();
    joint = dJointCreateContact(ode_.world(), ode_.contacts(), &c);
    dJointAttach(joint, robot_->tool_body(), nullptr);
    dJointSetFeedback(joint, &feedback_);
  }
  // Process: the tool tip sits back by its own deflection f_n / k_tool.
  const double f_n_prev = std::max(f_contact_W_.dot(n_W_), 0.0);
  const double x_tool = x - f_n_prev / kt_;
  const double v_t = ts.v_WT_W.dot(t_W_);  // feed velocity along t (−0.01 m/s for the five-bar's wall)
  if (config_.process.removal == RemovalModel::kGeometric) {
    depth_of_cut_ = profile_.depth_of_cut(s, x_tool, r, v_t);
    const ProcessForce pf = process_force(config_.process.params, depth_of_cut_, v_t, f_n_prev);
    f_process_W_ = pf.world(n_W_, t_W_);
    if (f_process_W_.squaredNorm() > 0.0) robot_->add_tool_force(f_process_W_, p_contact);
    profile_.cut(s, x_tool, r, depth_of_cut_ > 0.0 || sc.active);
  } else {
    // Grinding energy (removal_model.hpp): the wheel grinds the edge while it
    // touches it on the profile's cells; Eq. 17's force, Q = |F_t| v_s / u,
    // Q h of material this sub-step (a 45° chamfer; the base surface stays).
    const bool grinding = sc.active && profile_.covers(s);
    const ProcessForce pf = grinding ? grinding_force(config_.process.params, f_n_prev) : ProcessForce{};
    f_process_W_ = pf.world(n_W_, t_W_);
    if (f_process_W_.squaredNorm() > 0.0) robot_->add_tool_force(f_process_W_, p_contact);
    if (grinding) profile_.grind_chamfer(s, r, config_.process.grinding_energy.removal_rate_m3_per_s(pf.tangential_n) * h);
    depth_of_cut_ = grinding ? profile_.chamfer_leg_at(s) : 0.0;  // the chamfer leg under the tool
  }

  robot_->step(h);

  if (joint) {
    f_contact_W_ = Eigen::Vector3d(feedback_.f1[0], feedback_.f1[1], feedback_.f1[2]);
    dJointGroupEmpty(ode_.contacts());
  } else {
    f_contact_W_.setZero();
  }
  // F/T input, in S, about the tool centre: the sensor spring's wrench when
  // the sensor is in the load path (the tool's push on the link), else the
  // wrench of the environment on the tool (contact + process).
  Eigen::Vector3d F = f_contact_W_ + f_process_W_;
  Eigen::Vector3d tau = (p_contact - ts.p_WT_W).cross(F);
  if (robot_->sensor_in_load_path()) {
    const LoadPathWrench w = robot_->load_path_wrench_W();
    F = w.force_W;
    tau = w.torque_about_tool_W;
  }
  const Eigen::Matrix3d R_WS = sensor_frame_W();
  R_WS_last_ = R_WS;
  const Eigen::Vector3d F_S = R_WS.transpose() * F, tau_S = R_WS.transpose() * tau;
  sensor_.accumulate({F_S.x(), F_S.y(), F_S.z(), tau_S.x(), tau_S.y(), tau_S.z()}, h);
  // truth window
  const double fn = f_contact_W_.dot(n_W_);
  win_max_fn_ = std::max(win_max_fn_, fn);
  win_contact_ = win_contact_ || fn > 0.0;
  x = penetration_m();
  win_max_pen_ = std::max(win_max_pen_, x);
}

Eigen::Matrix3d Cell::sensor_frame_W() const noexcept {
  const double a = config_.devices.sensor_mount_angle_rad;
  Eigen::Matrix3d Rz;
  Rz << std::cos(a), -std::sin(a), 0.0, std::sin(a), std::cos(a), 0.0, 0.0, 0.0, 1.0;
  return robot_->tool_state().R_WS * Rz;
}

double Cell::sensor_output_normal_force_n() const noexcept {
  const auto& w = sensor_.latest().wrench;
  return (R_WS_last_ * Eigen::Vector3d(w[0], w[1], w[2])).dot(n_W_);
}

TruthSample Cell::truth_now() const noexcept {
  TruthSample s;
  s.t_s = time_s();
  const auto q = robot_->joint_positions();
  const auto qd = robot_->joint_velocities();
  s.joints = std::min(drives_.size(), s.q_rad.size());
  for (std::size_t j = 0; j < s.joints; ++j) {
    s.q_rad[j] = q[j];
    s.qd_rad_s[j] = qd[j];
    s.tau_command_nm[j] = drives_[j].commanded_torque_nm();
    s.tau_applied_nm[j] = drives_[j].applied_torque_nm();
  }
  const ToolState ts = robot_->tool_state();
  s.tool_x_m = ts.p_WT_W.x();
  s.tool_y_m = ts.p_WT_W.y();
  s.tool_vx_m_s = ts.v_WT_W.x();
  s.tool_vy_m_s = ts.v_WT_W.y();
  const double fn = f_contact_W_.dot(n_W_);
  s.contact_normal_force_n = fn;
  s.contact_normal_force_now_n = fn;
  s.contact_tangential_force_n = f_contact_W_.dot(t_W_);
  s.process_normal_force_n = f_process_W_.dot(n_W_);
  s.process_tangential_force_n = f_process_W_.dot(t_W_);
  s.penetration_m = penetration_m();
  s.max_penetration_m = s.penetration_m;
  s.surface_penetration_m = std::max(fn, 0.0) / kw_;
  s.tool_deflection_m = std::max(fn, 0.0) / kt_;
  s.in_contact = fn > 0.0;
  s.contact_phase = static_cast<int>(contact_.phase());
  s.contact_episodes = contact_.episodes();
  s.impact_speed_m_s = contact_.impact_speed_m_s();
  s.depth_of_cut_m = depth_of_cut_;
  s.removed_volume_m3 = removed_volume_m3();
  s.sensor_wrench = sensor_.latest().wrench;
  s.sensor_normal_force_n = sensor_output_normal_force_n();
  s.sensor_overload = sensor_.latest().overload;
  s.has_lift = robot_->has_external_lift();
  if (s.has_lift) {
    const Eigen::Vector3d lift = robot_->external_lift_W();
    s.lift_x_n = lift.x();
    s.lift_y_n = lift.y();
  }
  return s;
}

void Cell::emit_truth() noexcept {
  if (sink_) {
    TruthSample s = truth_now();
    s.contact_normal_force_n = std::max(win_max_fn_, s.contact_normal_force_now_n);
    s.max_penetration_m = std::max(win_max_pen_, s.penetration_m);
    s.in_contact = win_contact_;
    if (win_max_sensor_fn_ > -1e300) s.sensor_normal_force_n = win_max_sensor_fn_;
    sink_->record(s);
  }
  win_max_fn_ = 0.0;
  win_max_pen_ = -1e9;
  win_contact_ = false;
  win_max_sensor_fn_ = -1e300;
}

}  // namespace hil::plant

// Google Benchmark: one control cycle of SurfaceFinishingController::step
// (trajectory sample + inverse kinematics + supervisor + active law), per
// phase, plus the individual laws. Not a test: no assertions on speed.
// BM_FivebarLawStep: one cycle of the five-bar cell's law (FivebarLaw::step,
// Uddin & Nasu Eq. 13: blend trajectory, kinematics, dynamics M, H, G, F_f,
// the force loop) in its hybrid phase with the default configuration
// (hil/scenarios/fivebar_simulation.toml's task).
// BM_ElasticLawStep/0: one cycle of ElasticImpedanceLaw in I.C. (Barasuol et
// al.: z_d of Eq. 9 and its jet derivatives, the rotor loop Eq. 13-15)
// mid-line with a contact force; /1: the same in I.C.R.M.

#include <benchmark/benchmark.h>

#include <cmath>

#include "control/elastic_impedance_law.hpp"
#include "control/fivebar_law.hpp"
#include "control/surface_finishing_controller.hpp"

namespace hil::control {
namespace {

// A controller brought into the requested phase with synthetic measurements
// (no simulation needed: step() only needs plausible inputs).
struct Prepared {
  SurfaceFinishingController ctl;
  Measurement m;
};

void prepare(Prepared& p, Phase phase) {
  const TaskTrajectory& tr = p.ctl.trajectory();
  p.m.period_s = 0.004;
  auto at = [&](double t) {
    JointReference r;
    tr.joint_reference(tr.sample(t), r);
    p.m.t_s = t;
    p.m.q_rad = r.q_d_rad;
    p.m.qdot_rad_s = r.qdot_d_rad_s;
  };
  at(1.0);
  p.m.f_n_n = 0.0;
  if (phase == Phase::kFree) return;
  at(5.9);
  p.m.f_n_n = 10.0;  // first impact → transition
  p.ctl.step(p.m);
  if (phase == Phase::kTransition) return;
  for (double t = 6.0; p.ctl.phase() != Phase::kConstrained && t < 7.0; t += 0.004) {
    at(t);
    p.m.f_n_n = 45.0;
    p.ctl.step(p.m);
  }
  at(7.0);
  p.m.f_n_n = 45.0;
}

void BM_ControlCycle(benchmark::State& state) {
  const Phase phase = static_cast<Phase>(state.range(0));
  Prepared p;
  prepare(p, phase);
  if (p.ctl.phase() != phase) {
    state.SkipWithError("could not reach the requested phase");
    return;
  }
  const double t0 = p.m.t_s;
  for (auto _ : state) {
    Output o = p.ctl.step(p.m);
    benchmark::DoNotOptimize(o);
    p.m.t_s = t0;  // stay in the same phase and segment
  }
  state.SetLabel(to_string(phase));
}
BENCHMARK(BM_ControlCycle)
    ->Arg(static_cast<int>(Phase::kFree))
    ->Arg(static_cast<int>(Phase::kTransition))
    ->Arg(static_cast<int>(Phase::kConstrained));

void BM_AdaptiveFreeMotionLaw(benchmark::State& state) {
  AdaptiveFreeMotionLaw law;
  Measurement m;
  m.q_rad = Vector2(0.8, 1.6);
  m.qdot_rad_s = Vector2(0.2, -0.3);
  JointReference r;
  r.q_d_rad = Vector2(0.81, 1.59);
  for (auto _ : state) {
    LawOutput o = law.compute(m, r);
    benchmark::DoNotOptimize(o);
    law.reset();
  }
}
BENCHMARK(BM_AdaptiveFreeMotionLaw);

void BM_ConstrainedMotionLaw(benchmark::State& state) {
  const Arm2LinkKinematics kin;
  const StraightConstraint c(kin);
  ConstrainedMotionLaw law;
  Measurement m;
  kin.inverse({-0.1, 0.5505}, Elbow::kPositive, m.q_rad);
  m.qdot_rad_s = Vector2(0.1, -0.2);
  m.f_n_n = 44.0;
  JointReference r;
  kin.joint_reference({-0.1, 0.55}, {0.07, 0}, {0, 0}, Elbow::kPositive, r);
  const Vector3 beta(3.25, 0.12, 0.2);
  for (auto _ : state) {
    LawOutput o = law.compute(m, r, beta, c);
    benchmark::DoNotOptimize(o);
  }
}
BENCHMARK(BM_ConstrainedMotionLaw);

void BM_FivebarLawStep(benchmark::State& state) {
  FivebarLaw law{FivebarLawConfig{}};
  const FivebarLawConfig& cfg = law.config();
  const double t = cfg.approach_s + 0.5 * cfg.t_f_s;  // mid-path, hybrid phase
  Vector2 q;
  if (!law.dynamics().kinematics().inverse(cfg.path_start_m + 0.5 * (cfg.path_end_m - cfg.path_start_m), q)) {
    state.SkipWithError("mid-path point not reachable");
    return;
  }
  CellMeasurement m;
  m.t_s = t;
  m.period_s = 0.004;
  m.joints = 2;
  m.q_rad[0] = q[0];
  m.q_rad[1] = q[1];
  m.qdot_rad_s[0] = 0.01;
  m.qdot_rad_s[1] = -0.01;
  // The wall pushes back with f_d along n: f_W = f_d n, in S (x at q2 + π + δ).
  const double a = q[1] + 3.14159265358979323846 + cfg.sensor_mount_angle_rad;
  const Vector2 f_W = cfg.f_d_n * law.normal();
  m.force_S_n = Vector3(std::cos(a) * f_W.x() + std::sin(a) * f_W.y(), -std::sin(a) * f_W.x() + std::cos(a) * f_W.y(),
                        0.0);
  CellCommand c;
  for (auto _ : state) {
    c = law.step(m);
    benchmark::DoNotOptimize(c);
  }
  if (c.status != LawStatus::kOk) state.SkipWithError("the law left its normal operation (saturation stop?)");
  state.SetLabel(c.phase);
}
BENCHMARK(BM_FivebarLawStep);

void BM_ElasticLawStep(benchmark::State& state) {
  ElasticImpedanceLawConfig cfg;
  cfg.mode = state.range(0) == 0 ? ElasticLawMode::kElastic : ElasticLawMode::kRigidModel;
  ElasticImpedanceLaw law{cfg};
  const double t = cfg.settle_s + 0.5 * law.trajectory().duration_s();
  Vector2 q;
  if (!law.model().kinematics().inverse(law.trajectory().sample(t - cfg.settle_s).p_m, Elbow::kPositive, q)) {
    state.SkipWithError("mid-line point not reachable");
    return;
  }
  const Vector2 z = law.model().gravity(q).cwiseQuotient(cfg.model.stiffness_nm_rad);
  CellMeasurement m;
  m.t_s = t;
  m.period_s = 0.0005;
  m.joints = 2;
  m.has_load_side = true;
  for (int i = 0; i < 2; ++i) {
    m.q_load_rad[i] = q[i];
    m.qdot_load_rad_s[i] = 0.01 * (i == 0 ? 1 : -1);
    m.q_rad[i] = q[i] + z[i];
    m.qdot_rad_s[i] = m.qdot_load_rad_s[i];
  }
  m.force_S_n = Vector3(5.0, 20.0, 0.0);
  CellCommand c;
  for (auto _ : state) {
    c = law.step(m);
    benchmark::DoNotOptimize(c);
  }
  if (c.status != LawStatus::kOk) state.SkipWithError("the law did not step normally");
  state.SetLabel(cfg.mode == ElasticLawMode::kElastic ? "I.C." : "I.C.R.M.");
}
BENCHMARK(BM_ElasticLawStep)->Arg(0)->Arg(1);

}  // namespace
}  // namespace hil::control

BENCHMARK_MAIN();

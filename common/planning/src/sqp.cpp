// EETS + SQP (docs/model.md §6, paper §V.B): the EETS plan seeds NLopt's SLSQP. See
// sqp.hpp for the model and the handling of the field of view.
#include "sqp.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlopt.hpp>

#include "vantage/model/angles.hpp"
#include "vantage/model/motion.hpp"
#include "vantage/model/sensor.hpp"

namespace vantage::detail {

struct SqpModel::Trajectory {
  // Substep poses t = 1..N*Delta (index t-1) and their derivatives d/d omega_s, at
  // (t-1)*N + s for s = 0..N-1.
  std::vector<Pose> poses;
  std::vector<PoseDerivative> derivatives;
};

SqpModel::SqpModel(const PlanningProblem& problem, const std::vector<std::vector<double>>& seed)
    : problem_(problem),
      n_(problem.robots.size()),
      m_(problem.targets.size()),
      steps_(static_cast<std::size_t>(problem.lookahead)) {
  dim_ = n_ * steps_ + 1;
  for (std::size_t r = 0; r < n_; ++r) {
    const auto& robot = problem.robots[r];
    if (robot.spec.sensor.fov >= kTwoPi) angle_limited_ = false;
    Pose pose = robot.pose;
    const double dt = problem.step_duration / problem.substeps;
    for (std::size_t s = 0; s < steps_; ++s) {
      for (int q = 0; q < problem.substeps; ++q)
        pose = unicycle_substep(pose, robot.spec.speed, seed[r][s], dt);
      for (std::size_t j = 0; j < m_; ++j)
        if (is_visible(robot.spec.sensor, pose, problem.targets[j].estimate))
          bearings_.push_back({r, static_cast<int>(s), j});
    }
  }
  const std::size_t substeps_total = steps_ * static_cast<std::size_t>(problem.substeps);
  constraints_ = 2 * m_;
  if (problem.no_go_radius > 0.0) constraints_ += n_ * substeps_total * m_;
  constraints_ += bearings_.size() * (angle_limited_ ? 3 : 1);
  std::vector<double> seed_x;
  for (const auto& controls : seed) seed_x.insert(seed_x.end(), controls.begin(), controls.end());
  const double seed_objective = model_objective(seed_x.data());
  if (std::isfinite(seed_objective) && seed_objective > 0.0) scale_ = seed_objective;
}

void SqpModel::trajectories(const double* x, std::vector<Trajectory>& out, bool derivatives) const {
  out.resize(n_);
  const double dt = problem_.step_duration / problem_.substeps;
  const std::size_t total = steps_ * static_cast<std::size_t>(problem_.substeps);
  std::vector<PoseDerivative> d(steps_);  // of the current pose, per turn rate of the robot
  for (std::size_t r = 0; r < n_; ++r) {
    const auto& robot = problem_.robots[r];
    const double step_length = robot.spec.speed * dt;
    Trajectory& tr = out[r];
    tr.poses.resize(total);
    if (derivatives) tr.derivatives.resize(total * steps_);
    Pose pose = robot.pose;
    std::fill(d.begin(), d.end(), PoseDerivative{});
    for (std::size_t t = 1; t <= total; ++t) {
      const std::size_t s_now = (t - 1) / static_cast<std::size_t>(problem_.substeps);
      const double omega = x[r * steps_ + s_now];
      const double c = std::cos(pose.phi);
      const double sn = std::sin(pose.phi);
      if (derivatives) {
        for (std::size_t s = 0; s < steps_; ++s) {
          unicycle_substep_derivative(d[s], step_length, c, sn, dt, s == s_now ? 1.0 : 0.0);
          tr.derivatives[(t - 1) * steps_ + s] = d[s];
        }
      }
      // unicycle_substep with the cos/sin computed once for both.
      unicycle_advance(pose.x, pose.y, step_length, c, sn);
      pose.phi = unicycle_heading(pose.phi, omega, dt);
      tr.poses[t - 1] = pose;
    }
  }
}

void SqpModel::constraints(const double* x, double* values, double* jacobian) const {
  std::vector<Trajectory> traj;
  trajectories(x, traj, jacobian != nullptr);
  const double u = x[dim_ - 1];
  if (jacobian) std::fill(jacobian, jacobian + constraints_ * dim_, 0.0);
  const auto delta = static_cast<std::size_t>(problem_.substeps);

  // Model information per target and its gradient wrt the turn rates.
  std::vector<Sym2> info(m_);
  std::vector<double> grad(m_ * 3 * dim_, 0.0);  // [j][entry xx,xy,yy][var]
  for (std::size_t j = 0; j < m_; ++j) info[j] = Sym2::from(problem_.targets[j].information);
  for (const auto& b : bearings_) {
    const auto& robot = problem_.robots[b.robot];
    const std::size_t ti = (static_cast<std::size_t>(b.step) + 1) * delta - 1;
    const Pose& p = traj[b.robot].poses[ti];
    const auto& e = problem_.targets[b.target].estimate;
    const double dx = e.x() - p.x, dy = e.y() - p.y;
    const double r2 = dx * dx + dy * dy;
    const double sigma = robot.spec.sensor.bearing_sigma;
    add_bearing_information(dx, dy, r2, sigma, info[b.target]);
    if (!jacobian) continue;
    const BearingJacobian h = bearing_jacobian(dx, dy, r2);
    const BearingJacobianDerivative dh = bearing_jacobian_wrt_robot(dx, dy, r2);
    for (std::size_t s = 0; s < steps_; ++s) {
      const PoseDerivative& dp = traj[b.robot].derivatives[ti * steps_ + s];
      const Sym2 di = bearing_information_derivative(h, dh, sigma, dp.x, dp.y);
      const std::size_t var = b.robot * steps_ + s;
      grad[(b.target * 3 + 0) * dim_ + var] += di.xx;
      grad[(b.target * 3 + 1) * dim_ + var] += di.xy;
      grad[(b.target * 3 + 2) * dim_ + var] += di.yy;
    }
  }

  std::size_t row = 0;
  auto jac = [&](std::size_t r, std::size_t var) -> double& { return jacobian[r * dim_ + var]; };
  for (std::size_t j = 0; j < m_; ++j) {
    // In units of the information scale (detail/sqp.hpp), so that the rows and their
    // tolerance do not depend on the units of the information.
    const double a = info[j].xx / scale_, b = info[j].xy / scale_, c = info[j].yy / scale_;
    values[row] = 2.0 * u - (a + c);
    values[row + 1] = b * b - (a - u) * (c - u);
    if (jacobian) {
      for (std::size_t v = 0; v + 1 < dim_; ++v) {
        const double ga = grad[(j * 3 + 0) * dim_ + v] / scale_,
                     gb = grad[(j * 3 + 1) * dim_ + v] / scale_,
                     gc = grad[(j * 3 + 2) * dim_ + v] / scale_;
        jac(row, v) = -(ga + gc);
        jac(row + 1, v) = 2.0 * b * gb - (c - u) * ga - (a - u) * gc;
      }
      jac(row, dim_ - 1) = 2.0;
      jac(row + 1, dim_ - 1) = (c - u) + (a - u);
    }
    row += 2;
  }
  if (problem_.no_go_radius > 0.0) {
    const double R2 = problem_.no_go_radius * problem_.no_go_radius;
    for (std::size_t r = 0; r < n_; ++r) {
      for (std::size_t ti = 0; ti < traj[r].poses.size(); ++ti) {
        const Pose& p = traj[r].poses[ti];
        for (std::size_t j = 0; j < m_; ++j) {
          const auto& e = problem_.targets[j].estimate;
          const double dx = p.x - e.x(), dy = p.y - e.y();
          values[row] = (R2 - (dx * dx + dy * dy)) / R2;
          if (jacobian) {
            for (std::size_t s = 0; s < steps_; ++s) {
              const PoseDerivative& dp = traj[r].derivatives[ti * steps_ + s];
              jac(row, r * steps_ + s) = -(2.0 * dx * dp.x + 2.0 * dy * dp.y) / R2;
            }
          }
          ++row;
        }
      }
    }
  }
  for (const auto& b : bearings_) {
    const auto& robot = problem_.robots[b.robot];
    const std::size_t ti = (static_cast<std::size_t>(b.step) + 1) * delta - 1;
    const Pose& p = traj[b.robot].poses[ti];
    const auto& e = problem_.targets[b.target].estimate;
    const double dx = e.x() - p.x, dy = e.y() - p.y;
    const double r2 = dx * dx + dy * dy;
    const double range2 = robot.spec.sensor.range * robot.spec.sensor.range;
    values[row] = (r2 - range2) / range2;
    if (jacobian) {
      for (std::size_t s = 0; s < steps_; ++s) {
        const PoseDerivative& dp = traj[b.robot].derivatives[ti * steps_ + s];
        jac(row, b.robot * steps_ + s) = (-2.0 * dx * dp.x - 2.0 * dy * dp.y) / range2;
      }
    }
    ++row;
    if (!angle_limited_) continue;
    const double h = relative_bearing(dx, dy, p.phi);
    const double half = 0.5 * robot.spec.sensor.fov;
    values[row] = h - half;
    values[row + 1] = -h - half;
    if (jacobian) {
      const BearingJacobian dh_dtarget = bearing_jacobian(dx, dy, r2);
      for (std::size_t s = 0; s < steps_; ++s) {
        const PoseDerivative& dp = traj[b.robot].derivatives[ti * steps_ + s];
        const double dh = bearing_derivative(dh_dtarget, dp.x, dp.y, dp.phi);
        jac(row, b.robot * steps_ + s) = dh;
        jac(row + 1, b.robot * steps_ + s) = -dh;
      }
    }
    row += 2;
  }
}

double SqpModel::model_objective(const double* x) const {
  // Reads the N*n turn rates only (x[dim - 1] = t may be absent): trajectories() never
  // touches t. (It used to copy all dim values, reading one past a turn-rate-only array.)
  std::vector<Trajectory> traj;
  trajectories(x, traj, false);
  std::vector<Sym2> info(m_);
  for (std::size_t j = 0; j < m_; ++j) info[j] = Sym2::from(problem_.targets[j].information);
  const auto delta = static_cast<std::size_t>(problem_.substeps);
  for (const auto& b : bearings_) {
    const auto& robot = problem_.robots[b.robot];
    const Pose& p = traj[b.robot].poses[(static_cast<std::size_t>(b.step) + 1) * delta - 1];
    const auto& e = problem_.targets[b.target].estimate;
    const double dx = e.x() - p.x, dy = e.y() - p.y;
    const double r2 = dx * dx + dy * dy;
    add_bearing_information(dx, dy, r2, robot.spec.sensor.bearing_sigma, info[b.target]);
  }
  double j_min = std::numeric_limits<double>::infinity();
  for (const auto& i : info) j_min = std::min(j_min, objective_score<ObjectiveKind::min_eig>(i));
  return j_min;
}

namespace {

/// SLSQP's step tolerance relative to each variable's scale (omega_max; 1 for u).
constexpr double kSqpRelativeXtol = 1e-7;
/// The least relative gain in J for which SQP's plan replaces EETS's.
constexpr double kSqpLeastGain = 1e-9;
/// How far below the seed's objective (relative) u starts.
constexpr double kSqpStartBelowSeed = 1e-6;

struct NloptContext {
  const SqpModel* model;
};

double objective_t(unsigned n, const double* x, double* grad, void*) {
  if (grad) {
    std::fill(grad, grad + n, 0.0);
    grad[n - 1] = 1.0;
  }
  return x[n - 1];
}

void constraint_block(unsigned, double* result, unsigned, const double* x, double* grad,
                      void* data) {
  static_cast<NloptContext*>(data)->model->constraints(x, result, grad);
}

}  // namespace

/// Refines `seed` (an EETS result for `problem`); returns it unchanged (status seed_kept)
/// unless SLSQP finds a feasible plan with a strictly larger true objective.
PlanResult refine_with_sqp(const PlanningProblem& problem, PlanResult seed,
                           const Deadline& deadline) {
  if (!seed.ok() || seed.status == PlanStatus::stopped) return seed;
  std::vector<std::vector<double>> seed_controls;
  std::vector<TurnRatePlan> seed_plan;
  for (const auto& rp : seed.robots) {
    if (rp.step_multiplier == 1) {
      seed_controls.push_back(rp.controls);
    } else {
      // A zero-information plan spans c steps per control; on the normal horizon its
      // first control is what will be applied, held for the N steps.
      seed_controls.push_back(
          std::vector<double>(static_cast<std::size_t>(problem.lookahead), rp.controls.front()));
    }
    seed_plan.push_back({seed_controls.back(), 1});
  }
  const PlanEvaluation seed_eval = evaluate_plan(problem, seed_plan);
  if (!seed_eval.feasible()) {
    seed.status = PlanStatus::seed_kept;
    seed.message = "EETS plan enters a no-go zone (least-violation fallback); not refined";
    return seed;
  }
  if (!objective_traits(problem.objective).sqp_supported) {
    seed.status = PlanStatus::seed_kept;
    seed.message = "SQP refinement is defined for min_eig only; EETS plan kept";
    return seed;
  }
  SqpModel model(problem, seed_controls);
  const std::size_t dim = model.dimension();
  std::vector<double> x(dim), lower(dim), upper(dim);
  for (std::size_t r = 0; r < problem.robots.size(); ++r) {
    for (std::size_t s = 0; s < static_cast<std::size_t>(problem.lookahead); ++s) {
      const std::size_t v = r * static_cast<std::size_t>(problem.lookahead) + s;
      x[v] = seed_controls[r][s];
      lower[v] = -problem.robots[r].spec.max_turn_rate;
      upper[v] = problem.robots[r].spec.max_turn_rate;
    }
  }
  // u starts strictly inside the lambda_min rows: at u = 1 the binding target's determinant
  // row is zero up to its rounding, whose sign then steered the first step (docs/model.md §6).
  x[dim - 1] =
      (1.0 - kSqpStartBelowSeed) * model.model_objective(x.data()) / model.information_scale();
  lower[dim - 1] = -HUGE_VAL;
  upper[dim - 1] = HUGE_VAL;
  // Stopping tolerances in the problem's units (detail/sqp.hpp, "Units"): a turn rate to
  // 1e-7 of its robot's bound, u (the objective over the seed's) to 1e-7 and 1e-10.
  std::vector<double> xtol(dim, kSqpRelativeXtol);
  for (std::size_t r = 0; r < problem.robots.size(); ++r)
    for (std::size_t s = 0; s < static_cast<std::size_t>(problem.lookahead); ++s)
      if (problem.robots[r].spec.max_turn_rate > 0.0)
        xtol[r * static_cast<std::size_t>(problem.lookahead) + s] =
            kSqpRelativeXtol * problem.robots[r].spec.max_turn_rate;

  std::uint64_t evaluations = 0;
  try {
    nlopt::opt opt(nlopt::LD_SLSQP, static_cast<unsigned>(dim));
    opt.set_lower_bounds(lower);
    opt.set_upper_bounds(upper);
    opt.set_max_objective(objective_t, nullptr);
    NloptContext ctx{&model};
    opt.add_inequality_mconstraint(constraint_block, &ctx,
                                   std::vector<double>(model.constraint_count(), 1e-10));
    opt.set_xtol_abs(xtol);
    opt.set_ftol_abs(1e-10);
    opt.set_maxeval(200);
    if (!deadline.unlimited()) opt.set_maxtime(std::max(1e-4, deadline.seconds_left()));
    double value = 0.0;
    opt.optimize(x, value);
    evaluations = static_cast<std::uint64_t>(opt.get_numevals());
  } catch (const std::exception&) {
    // roundoff_limited, forced stop, ... : x holds the last iterate; the exact check below
    // decides whether it is any good.
  }
  std::vector<TurnRatePlan> refined;
  for (std::size_t r = 0; r < problem.robots.size(); ++r) {
    TurnRatePlan seq;
    for (std::size_t s = 0; s < static_cast<std::size_t>(problem.lookahead); ++s) {
      const double lim = problem.robots[r].spec.max_turn_rate;
      seq.controls.push_back(
          std::clamp(x[r * static_cast<std::size_t>(problem.lookahead) + s], -lim, lim));
    }
    refined.push_back(seq);
  }
  const PlanEvaluation ev = evaluate_plan(problem, refined);
  seed.evaluations += evaluations;
  // Strictly better by more than rounding: a gain of 1e-9 of J or less is within the noise
  // of the information's own rounding, and accepting it would make the plan depend on that.
  if (ev.feasible() && ev.objective > seed.objective + kSqpLeastGain * std::fabs(seed.objective)) {
    for (std::size_t r = 0; r < refined.size(); ++r) {
      seed.robots[r].controls = refined[r].controls;
      seed.robots[r].option_indices.assign(refined[r].controls.size(), -1);
      seed.robots[r].step_multiplier = 1;
      seed.robots[r].turned_to_nearest = false;
    }
    seed.message = "SLSQP improved the EETS plan from " + std::to_string(seed.objective) + " to " +
                   std::to_string(ev.objective);
    seed.objective = ev.objective;
    seed.tiebreak = ev.tiebreak;
    // The bound is on the discrete problem, which a continuous plan may beat: still a bound
    // on the discrete optimum when raised to the plan's J, and never below the objective.
    seed.bound = std::max(seed.bound, ev.objective);
    seed.status = PlanStatus::refined;
  } else {
    seed.status = PlanStatus::seed_kept;
    seed.message =
        std::string(ev.feasible() ? "SLSQP found no plan better than EETS's by more than 1e-9"
                                  : "SLSQP's plan enters a no-go zone") +
        "; EETS plan kept";
  }
  return seed;
}

}  // namespace vantage::detail

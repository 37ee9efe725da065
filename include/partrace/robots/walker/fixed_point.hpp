#pragma once
/// \file
/// The walker's stride map and the search for its fixed point (a periodic gait), with the same
/// TimeStepper that simulates the traces. Units as in walker_params.hpp.
///
/// The Poincare section is the heel strike. The stride map takes a GaitState (all eight numbers)
/// with the left leg in stance, its foot just landed, simulates until the right foot lands ahead
/// (GaitTracker), and returns the GaitState with the right leg in stance read in the mirror, which
/// is again a left-stance state: the walker is symmetric under y -> -y, so a fixed point of this
/// one-step map is a symmetric two-step gait (yaw alternates in sign from step to step). After a
/// heel strike both feet touch, so the map's image is seven-dimensional and one eigenvalue of its
/// Jacobian is about 0.
///
/// Where exactly on the section: the heel strike is detected from the stepper's contact events,
/// but the stepper lands a foot anywhere within ContactSettings::touch_distance of the ramp and
/// may start the impact a mini-step early, which would make the map jump by that much. So the
/// map finds the *touchdown* itself: from the last step before the heel strike it steps the walker
/// once more in a copy of the world without that foot's contact, with the step length solved
/// (secant iterations) so that the foot's lowest rim point ends exactly on the ramp. The map's
/// output is the state one step (params.time_step) after the touchdown, taken by one step of the
/// real world, which holds the plastic impact. Both steps are the TimeStepper's own.
///
/// The discrete walker is mirror-symmetric only up to O(time_step): the Model's root is the left
/// leg, so semi-implicit Euler treats left and right stance slightly differently (with a 1e-3 step
/// a right-stance step from the same gait state lands 5e-4 later, with 2.5e-4 about 1.2e-4
/// later), and `walk` starts each impact within a step rather than over a whole one. A walk from
/// the fixed point therefore settles on a nearby two-step cycle whose steps differ by about 0.1 %.

#include <partrace/robots/walker/walker_gait.hpp>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include <algorithm>
#include <complex>
#include <limits>
#include <string_view>

namespace partrace::robots::walker {

/// How a stride ended.
enum class StrideOutcome {
  heel_strike,  ///< the swing foot landed ahead: the stride is complete
  fell,         ///< the walker fell (FallCriteria) before landing
  timed_out,    ///< no heel strike within StrideOptions::max_duration
  step_failed,  ///< the stepper failed, or the landing foot was already down (it scuffed and dragged) so no touchdown was found
};

/// The name of a stride outcome, as written in reports.
constexpr std::string_view to_string(StrideOutcome outcome) {
  switch (outcome) {
    case StrideOutcome::heel_strike: return "heel_strike";
    case StrideOutcome::fell: return "fell";
    case StrideOutcome::timed_out: return "timed_out";
    case StrideOutcome::step_failed: return "step_failed";
  }
  return "unknown";
}

/// What the stride map is asked to do.
struct StrideOptions {
  double max_duration = 3.0;  ///< a stride longer than this (sqrt(l / g)) times out; the nominal one lasts 1.02
  FallCriteria fall{};        ///< when the stride ends in a fall
  double min_strike_angle = default_min_strike_angle;  ///< see GaitTracker (rad)
};

/// One stride: heel strike to heel strike.
struct Stride {
  StrideOutcome outcome = StrideOutcome::timed_out;
  GaitState end{};            ///< the map's output: after the heel strike, new stance leg read in the mirror
  double period = 0.0;        ///< time from touchdown to touchdown (sqrt(l / g))
  /// Along the ramp (world x) from the stance foot's contact at the start (one step after its
  /// landing, about 6e-5 past its landing point) to the landing point (l).
  double step_length = 0.0;
  double foot_spacing = 0.0;  ///< across the ramp (world y), likewise (l)
  double hip_height = 0.0;    ///< height of the hinge midpoint above the ramp at the landing (l)
  double swing_clearance = std::numeric_limits<double>::infinity();  ///< least swing-foot height while the legs pass (l)
  int scuffs = 0;             ///< swing-foot touches before the landing

  /// True when the stride ended in a heel strike.
  bool completed() const { return outcome == StrideOutcome::heel_strike; }
};

/// The stride map of one walker: owns the walker's World and the copy without the right foot's
/// contact that finds the touchdown.
class StrideMap {
 public:
  /// The stride map of the walker of `params` (validated; throws std::invalid_argument naming a bad field).
  explicit StrideMap(const Params& params, const StrideOptions& options = {})
      : params_(params),
        options_(options),
        world_(build_world(params)),
        coasting_world_(detail::assemble_world(params, Leg::right)) {}

  const Params& params() const { return params_; }  ///< the walker
  const World& world() const { return world_; }     ///< the World it is simulated in

  /// One stride from `start` (left leg in stance, its foot one step after landing, at the world
  /// origin) to one step after the right foot's touchdown. The swing clearance is the least
  /// height of the swing foot, after each step, while the legs are within the least strike angle
  /// of each other.
  Stride operator()(const GaitState& start) const {
    const double dt = params_.time_step;
    TimeStepper<> stepper(world_);
    GaitTracker tracker(world_, params_, Leg::left, options_.min_strike_angle);
    State state = make_state(params_, start, Leg::left);
    State before_step = state;
    const Vector3 stance_contact = posture(params_, state).left_foot;
    Stride result;
    const long steps = std::lround(options_.max_duration / dt);
    for (long k = 0; k < steps; ++k) {
      const double t = static_cast<double>(k) * dt;
      before_step.q = state.q;
      before_step.v = state.v;
      if (stepper.step(tracker, state, t, dt) != StepStatus::ok) {
        result.outcome = StrideOutcome::step_failed;
        break;
      }
      if (tracker.heel_strike_count() > 0) {
        finish_at_touchdown(before_step, t, stance_contact, result);
        break;
      }
      const Posture now = posture(params_, state);
      if (has_fallen(now, options_.fall)) {
        result.outcome = StrideOutcome::fell;
        break;
      }
      if (std::abs(state.q(hip_angle_index)) < options_.min_strike_angle) {
        result.swing_clearance = std::min(result.swing_clearance, now.right_foot.z());
      }
    }
    result.scuffs = tracker.scuff_count();
    return result;
  }

 private:
  // Iterations and the height tolerance (l) of the touchdown search.
  static constexpr int touchdown_iterations = 30;
  static constexpr double touchdown_tolerance = 1e-14;

  // `state` after one step of `duration` from time `t` in the world without the right foot's contact.
  bool coast(State& state, double t, double duration) const {
    TimeStepper<> stepper(coasting_world_);
    Unactuated passive;
    return stepper.step(passive, state, t, duration) == StepStatus::ok;
  }

  // From `before` (time `t`, the right foot above the ramp, landing within about a step), finds
  // the touchdown, takes the impact step, and fills `result`.
  void finish_at_touchdown(const State& before, double t, const Vector3& stance_contact, Stride& result) const {
    const double dt = params_.time_step;
    auto height_after = [&](double duration, State& reached) {
      reached = before;
      if (duration > 0.0 && !coast(reached, t, duration)) return std::numeric_limits<double>::quiet_NaN();
      return posture(params_, reached).right_foot.z();
    };
    State touchdown = before;
    double earlier = 0.0;
    double earlier_height = height_after(earlier, touchdown);
    double later = dt;
    double later_height = height_after(later, touchdown);
    for (int i = 0; i < touchdown_iterations && std::abs(later_height) > touchdown_tolerance; ++i) {
      if (!std::isfinite(later_height) || later_height == earlier_height) break;
      const double next = later - later_height * (later - earlier) / (later_height - earlier_height);
      earlier = later;
      earlier_height = later_height;
      later = next;
      later_height = height_after(later, touchdown);
    }
    if (!(later >= 0.0 && later <= 2.0 * dt && std::abs(later_height) <= 1e3 * touchdown_tolerance)) {
      result.outcome = StrideOutcome::step_failed;
      return;
    }
    const Posture landing = posture(params_, touchdown);
    State after = touchdown;
    TimeStepper<> impact_stepper(world_);
    Unactuated passive;
    if (impact_stepper.step(passive, after, t + later, dt) != StepStatus::ok) {
      result.outcome = StrideOutcome::step_failed;
      return;
    }
    result.outcome = StrideOutcome::heel_strike;
    result.end = gait_state(params_, after, Leg::right);
    // The start is one step after the previous touchdown, the end one step after this one.
    result.period = t + later + dt;
    result.step_length = landing.right_foot.x() - stance_contact.x();
    result.foot_spacing = std::abs(landing.right_foot.y() - stance_contact.y());
    result.hip_height = landing.hip_height;
  }

  Params params_;
  StrideOptions options_;
  World world_;
  World coasting_world_;  // world_ without the right foot's contact with the ramp
};

/// What the fixed-point search is asked to do.
struct FixedPointOptions {
  int max_iterations = 10;        ///< Newton iterations
  double tolerance = 1e-9;        ///< accept when max |S(x) - x| is below this (rad, rad per sqrt(l / g))
  /// Central-difference step for the Jacobian (rad, rad per sqrt(l / g)). The map is smooth
  /// enough that steps from 1e-7 to 1e-4 give the same nominal Jacobian to 1e-4.
  double difference_step = 1e-6;
  int max_halvings = 6;           ///< step halvings when a Newton step does not reduce the residual
  StrideOptions stride{};         ///< options of every stride-map evaluation
};

/// The result of a fixed-point search.
struct FixedPoint {
  bool converged = false;    ///< the residual fell below the tolerance
  int iterations = 0;        ///< Newton iterations taken
  double residual = 0.0;     ///< max |S(x) - x| at `state`
  GaitState state{};         ///< the (approximate) fixed point
  Stride stride{};           ///< the stride from `state`, with the gait's period, step length, ...
  Eigen::Matrix<double, 8, 8> jacobian = Eigen::Matrix<double, 8, 8>::Zero();  ///< dS/dx at `state` (central differences)
  /// Eigenvalues of the Jacobian, largest modulus first. One is about 0: after a heel strike both
  /// feet touch, so the map's image is seven-dimensional.
  Eigen::Matrix<std::complex<double>, 8, 1> eigenvalues = Eigen::Matrix<std::complex<double>, 8, 1>::Zero();
  bool stable = false;       ///< converged and every eigenvalue inside the unit circle
  std::string_view failure;  ///< why the search stopped early ("" if it did not)

  /// Moduli of the eigenvalues, largest first.
  Eigen::Matrix<double, 8, 1> eigenvalue_moduli() const { return eigenvalues.cwiseAbs(); }
};

namespace detail {

/// The central-difference Jacobian of the stride map at `x`; false if a perturbed stride failed.
inline bool stride_jacobian(const StrideMap& stride, const Eigen::Matrix<double, 8, 1>& x, double difference_step,
                            Eigen::Matrix<double, 8, 8>& jacobian) {
  for (int j = 0; j < 8; ++j) {
    Eigen::Matrix<double, 8, 1> ahead = x;
    Eigen::Matrix<double, 8, 1> behind = x;
    ahead(j) += difference_step;
    behind(j) -= difference_step;
    const Stride plus = stride(GaitState::from_vector(ahead));
    const Stride minus = stride(GaitState::from_vector(behind));
    if (!plus.completed() || !minus.completed()) return false;
    jacobian.col(j) = (plus.end.vector() - minus.end.vector()) / (2.0 * difference_step);
  }
  return true;
}

/// Eigenvalues of `matrix`, largest modulus first.
inline Eigen::Matrix<std::complex<double>, 8, 1> sorted_eigenvalues(const Eigen::Matrix<double, 8, 8>& matrix) {
  Eigen::Matrix<std::complex<double>, 8, 1> values = Eigen::EigenSolver<Eigen::Matrix<double, 8, 8>>(matrix, false).eigenvalues();
  std::sort(values.begin(), values.end(), [](const auto& a, const auto& b) { return std::abs(a) > std::abs(b); });
  return values;
}

}  // namespace detail

/// Searches for the fixed point of the stride map of the walker of `params` by Newton's method on
/// S(x) - x = 0 from `guess`, with a central-difference Jacobian and step halving, then labels it
/// stable or unstable by the Jacobian's eigenvalues there. Throws std::invalid_argument if the
/// params are invalid.
inline FixedPoint find_fixed_point(const Params& params, const GaitState& guess = reference_fixed_point,
                                   const FixedPointOptions& options = {}) {
  const StrideMap stride(params, options.stride);
  FixedPoint result;
  Eigen::Matrix<double, 8, 1> x = guess.vector();
  Stride current = stride(guess);
  if (!current.completed()) {
    result.state = guess;
    result.stride = current;
    result.failure = "the first guess does not complete a stride";
    return result;
  }
  Eigen::Matrix<double, 8, 1> residual = current.end.vector() - x;
  const Eigen::Matrix<double, 8, 8> identity = Eigen::Matrix<double, 8, 8>::Identity();
  while (residual.cwiseAbs().maxCoeff() >= options.tolerance && result.iterations < options.max_iterations) {
    ++result.iterations;
    if (!detail::stride_jacobian(stride, x, options.difference_step, result.jacobian)) {
      result.failure = "a perturbed stride did not complete";
      break;
    }
    const Eigen::Matrix<double, 8, 1> newton_step = (result.jacobian - identity).fullPivLu().solve(-residual);
    bool improved = false;
    for (int halving = 0; halving <= options.max_halvings && !improved; ++halving) {
      const Eigen::Matrix<double, 8, 1> trial = x + std::ldexp(1.0, -halving) * newton_step;
      const Stride attempt = stride(GaitState::from_vector(trial));
      if (!attempt.completed()) continue;
      const Eigen::Matrix<double, 8, 1> trial_residual = attempt.end.vector() - trial;
      if (trial_residual.cwiseAbs().maxCoeff() < residual.cwiseAbs().maxCoeff()) {
        x = trial;
        current = attempt;
        residual = trial_residual;
        improved = true;
      }
    }
    if (!improved) {
      result.failure = "no Newton step reduced the residual";
      break;
    }
  }
  result.state = GaitState::from_vector(x);
  result.stride = current;
  result.residual = residual.cwiseAbs().maxCoeff();
  result.converged = result.residual < options.tolerance;
  if (!result.converged && result.failure.empty()) result.failure = "the residual did not fall below the tolerance";
  if (!detail::stride_jacobian(stride, x, options.difference_step, result.jacobian)) {
    if (result.failure.empty()) result.failure = "a perturbed stride did not complete";
    return result;
  }
  result.eigenvalues = detail::sorted_eigenvalues(result.jacobian);
  result.stable = result.converged && result.eigenvalues.cwiseAbs().maxCoeff() < 1.0;
  return result;
}

}  // namespace partrace::robots::walker

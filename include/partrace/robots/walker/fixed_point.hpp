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
/// output is the state one step (`time_step`) after the touchdown, taken by one step of the
/// real world, which holds the plastic impact. Both steps are the TimeStepper's own.
///
/// A walker with legs of different masses (m1 != m2) is not mirror-symmetric, and a fixed point of
/// the one-step map is then no gait at all (a trace from it falls within a few steps). Its gait is
/// a two-step cycle: the search then uses the *cycle map*, a left-stance stride followed by a
/// right-stance stride, whose output is again a left-stance state (FixedPoint::strides_per_cycle).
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
#include <array>
#include <complex>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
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

/// The stride map of one walker: owns the walker's World and the copies without one foot's
/// contact that find the touchdown.
class StrideMap {
 public:
  /// The stride map of the walker of `params` (validated; throws std::invalid_argument naming a bad field).
  explicit StrideMap(const Params& params, const StrideOptions& options = {})
      : params_(params),
        options_(options),
        world_(build_world(params)),
        coasting_worlds_{detail::assemble_world(params, Leg::left), detail::assemble_world(params, Leg::right)} {}

  const Params& params() const { return params_; }  ///< the walker
  const World& world() const { return world_; }     ///< the World it is simulated in

  /// One stride from `start` (`stance` in stance, its foot one step after landing, at the world
  /// origin; a right-stance state is read in the mirror, see GaitState) to one step after the
  /// other foot's touchdown; the end is read with that leg in stance. The swing clearance is the
  /// least height of the swing foot, after each step, while the legs are within the least strike
  /// angle of each other.
  Stride operator()(const GaitState& start, Leg stance = Leg::left) const {
    const double dt = time_step;
    const Leg swing = other(stance);
    GaitTracker tracker(world_, params_, stance, options_.min_strike_angle);
    State state = make_state(params_, start, stance);
    State before_step = state;
    const Vector3 stance_contact = posture(params_, state).foot(stance);
    Stride result;
    const long steps = std::lround(options_.max_duration / dt);
    std::optional<double> heel_strike_step;  // start time of the step in which the heel struck
    {
      // The stride's stepper is gone before the touchdown search makes its own, so that one
      // stepper at a time holds a solver's workspace (a particle's memory in flight).
      TimeStepper<> stepper(world_);
      for (long k = 0; k < steps; ++k) {
        const double t = static_cast<double>(k) * dt;
        before_step.q = state.q;
        before_step.v = state.v;
        if (stepper.step(tracker, state, t, dt) != StepStatus::ok) {
          result.outcome = StrideOutcome::step_failed;
          break;
        }
        if (tracker.heel_strike_count() > 0) {
          heel_strike_step = t;
          break;
        }
        if (has_fallen(balance(params_, state), options_.fall)) {
          result.outcome = StrideOutcome::fell;
          break;
        }
        if (std::abs(state.q(hip_angle_index)) < options_.min_strike_angle) {
          result.swing_clearance = std::min(result.swing_clearance, foot_height(params_, state, swing));
        }
      }
    }
    if (heel_strike_step) finish_at_touchdown(before_step, *heel_strike_step, swing, stance_contact, result);
    result.scuffs = tracker.scuff_count();
    return result;
  }

 private:
  // Iterations and the height tolerance (l) of the touchdown search.
  static constexpr int touchdown_iterations = 30;
  static constexpr double touchdown_tolerance = 1e-14;

  // `state` after one step of `duration` from time `t` in the world without `swing`'s foot contact.
  bool coast(Leg swing, State& state, double t, double duration) const {
    TimeStepper<> stepper(coasting_worlds_[swing == Leg::left ? 0 : 1]);
    Unactuated passive;
    return stepper.step(passive, state, t, duration) == StepStatus::ok;
  }

  // From `before` (time `t`, the `swing` foot above the ramp, landing within about a step), finds
  // the touchdown, takes the impact step, and fills `result`.
  void finish_at_touchdown(const State& before, double t, Leg swing, const Vector3& stance_contact, Stride& result) const {
    const double dt = time_step;
    auto height_after = [&](double duration, State& reached) {
      reached = before;
      if (duration > 0.0 && !coast(swing, reached, t, duration)) return std::numeric_limits<double>::quiet_NaN();
      return posture(params_, reached).foot(swing).z();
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
    result.end = gait_state(params_, after, swing);
    // The start is one step after the previous touchdown, the end one step after this one.
    result.period = t + later + dt;
    result.step_length = landing.foot(swing).x() - stance_contact.x();
    result.foot_spacing = std::abs(landing.foot(swing).y() - stance_contact.y());
    result.hip_height = landing.hip_height;
  }

  Params params_;
  StrideOptions options_;
  World world_;
  std::array<World, 2> coasting_worlds_;  // world_ without the left, and without the right, foot's contact with the ramp
};

/// How many strides make one cycle of the gait of `params`: 1 for a mirror-symmetric walker
/// (m1 == m2), whose gait repeats every step in the mirror, 2 otherwise.
inline int strides_per_cycle(const Params& params) { return params.m1 == params.m2 ? 1 : 2; }

/// The strides of one gait cycle.
struct Cycle {
  std::array<Stride, 2> strides{};  ///< left stance first, then (two-stride cycles) right stance
  int count = 1;                    ///< strides in the cycle, 1 or 2

  /// True when every stride ended in a heel strike.
  bool completed() const { return strides[0].completed() && (count == 1 || strides[1].completed()); }
  /// The cycle map's output: a left-stance state (mirrored for a one-stride cycle).
  const GaitState& end() const { return strides[static_cast<std::size_t>(count - 1)].end; }
};

/// The cycle map of one walker: `strides` (1 or 2) strides from a left-stance GaitState.
class CycleMap {
 public:
  /// The cycle map of the walker of `params` with `strides` strides per cycle (validated;
  /// throws std::invalid_argument naming a bad field or a stride count other than 1 or 2).
  CycleMap(const Params& params, int strides, const StrideOptions& options = {}) : stride_(params, options), strides_(strides) {
    if (strides != 1 && strides != 2) throw std::invalid_argument("CycleMap: strides must be 1 or 2, got " + std::to_string(strides));
  }

  /// One cycle from the left-stance state `start`; stops at the first stride that does not complete.
  Cycle operator()(const GaitState& start) const {
    Cycle cycle;
    cycle.count = strides_;
    cycle.strides[0] = stride_(start, Leg::left);
    ++strides_simulated_;
    if (strides_ == 2 && cycle.strides[0].completed()) {
      cycle.strides[1] = stride_(cycle.strides[0].end, Leg::right);
      ++strides_simulated_;
    }
    return cycle;
  }

  const StrideMap& stride_map() const { return stride_; }        ///< the strides' map
  long strides_simulated() const { return strides_simulated_; }  ///< strides simulated so far, the search's unit of cost

 private:
  StrideMap stride_;
  int strides_;
  mutable long strides_simulated_ = 0;
};

/// What the fixed-point search is asked to do.
struct FixedPointOptions {
  int max_iterations = 15;        ///< Newton iterations (2 to 10 is typical)
  double tolerance = 1e-9;        ///< accept when max |S(x) - x| is below this (rad, rad per sqrt(l / g))
  /// Forward-difference step of the Newton iterations' Jacobian (rad, rad per sqrt(l / g)). An
  /// iteration that reduces no residual retries with steps 10 times smaller and larger.
  double difference_step = 1e-6;
  /// Central-difference step of the Jacobian whose eigenvalues label the fixed point (rad, rad
  /// per sqrt(l / g)). The map of a symmetric walker is smooth (steps from 1e-7 to 1e-4 give the
  /// same Jacobian to 1e-4), but the two-stride map of an asymmetric one is only piecewise
  /// smooth: its derivative changes by O(1) every few 1e-6 (the second stride's impact), so
  /// finer steps give eigenvalues that jump between pieces (moduli up to 2 for walkers that walk
  /// 28 steps). A step of 1e-4 spans many pieces and measures the slope that governs the walk.
  double eigenvalue_difference_step = 1e-4;
  int max_halvings = 6;           ///< step halvings when a Newton step does not reduce the residual
  /// Strides per cycle of the map whose fixed point is sought (1 or 2); 0 chooses
  /// strides_per_cycle(params): 1 for a symmetric walker, 2 when m1 != m2.
  int strides_per_cycle = 0;
  /// When the guess does not complete a two-stride cycle, the search first finds the cycle of the
  /// walker with half the mass difference m1 - m2 and starts from it, nesting up to this deep.
  int continuation_depth = 2;
  /// The search (Newton iterations and continuation together) gives up after simulating this
  /// many strides (about 1000 time steps each). A search that converges needs 10 to 80; one that
  /// would fail can otherwise spend thousands, which dominates an ensemble of walkers.
  long max_search_strides = 150;
  /// The cycle map's Jacobian dC/dx to start Broyden's updates from (e.g.
  /// CyclePrediction::state_jacobian(), the nominal walker's); without it the first Newton
  /// iteration measures one by forward differences (8 cycles). A step it gives that reduces no
  /// residual makes the search measure a fresh one, as after any failed step.
  std::optional<Eigen::Matrix<double, 8, 8>> initial_jacobian;
  StrideOptions stride{};         ///< options of every stride-map evaluation
};

/// The result of a fixed-point search.
struct FixedPoint {
  bool converged = false;    ///< the residual fell below the tolerance
  int iterations = 0;        ///< Newton iterations taken
  double residual = 0.0;     ///< max |S(x) - x| at `state`
  GaitState state{};         ///< the (approximate) fixed point: a left-stance state just after a heel strike
  int strides_per_cycle = 1;  ///< strides of the cycle map (1: symmetric walker; 2: m1 != m2)
  Stride stride{};           ///< the (left-stance) stride from `state`, with the gait's period, step length, ...
  Stride second_stride{};    ///< the right-stance stride that closes a two-stride cycle (not run for one-stride cycles)
  /// dC/dx of the cycle map at `state` (central differences, FixedPointOptions::eigenvalue_difference_step)
  Eigen::Matrix<double, 8, 8> jacobian = Eigen::Matrix<double, 8, 8>::Zero();
  /// Eigenvalues of the cycle map's Jacobian, largest modulus first (for a two-stride cycle, the
  /// products of both strides' linearisations). One is about 0: after a heel strike both feet
  /// touch, so the map's image is seven-dimensional.
  Eigen::Matrix<std::complex<double>, 8, 1> eigenvalues = Eigen::Matrix<std::complex<double>, 8, 1>::Zero();
  bool stable = false;       ///< converged and every eigenvalue inside the unit circle
  std::string_view failure;  ///< why the search stopped early ("" if it did not)
  long strides_simulated = 0;  ///< strides the search and the labelling simulated (cost)

  /// Moduli of the eigenvalues, largest first.
  Eigen::Matrix<double, 8, 1> eigenvalue_moduli() const { return eigenvalues.cwiseAbs(); }
};

namespace detail {

using GaitVector = Eigen::Matrix<double, 8, 1>;
using GaitMatrix = Eigen::Matrix<double, 8, 8>;

/// The forward-difference Jacobian of the cycle map at `x`, whose image is `image`; false if a
/// perturbed cycle failed.
inline bool cycle_jacobian(const CycleMap& cycle, const GaitVector& x, const GaitVector& image, double difference_step,
                           GaitMatrix& jacobian) {
  for (int j = 0; j < 8; ++j) {
    GaitVector ahead = x;
    ahead(j) += difference_step;
    const Cycle perturbed = cycle(GaitState::from_vector(ahead));
    if (!perturbed.completed()) return false;
    jacobian.col(j) = (perturbed.end().vector() - image) / difference_step;
  }
  return true;
}

/// The central-difference Jacobian of the cycle map at `x`; false if a perturbed cycle failed.
inline bool central_cycle_jacobian(const CycleMap& cycle, const GaitVector& x, double difference_step, GaitMatrix& jacobian) {
  for (int j = 0; j < 8; ++j) {
    GaitVector ahead = x;
    GaitVector behind = x;
    ahead(j) += difference_step;
    behind(j) -= difference_step;
    const Cycle plus = cycle(GaitState::from_vector(ahead));
    const Cycle minus = cycle(GaitState::from_vector(behind));
    if (!plus.completed() || !minus.completed()) return false;
    jacobian.col(j) = (plus.end().vector() - minus.end().vector()) / (2.0 * difference_step);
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

namespace detail {

/// Newton's method on C(x) - x = 0 for `cycle` from `guess`, filling `result` (state, strides,
/// residual, convergence, failure, iterations; the Jacobian is the last one used).
inline void newton_search(const CycleMap& cycle, const GaitState& guess, const FixedPointOptions& options, FixedPoint& result) {
  result.iterations = 0;
  result.failure = {};
  const long spent_before = result.strides_simulated - cycle.strides_simulated();
  auto over_budget = [&] { return spent_before + cycle.strides_simulated() >= options.max_search_strides; };
  auto keep = [&result](const Cycle& reached) {
    result.stride = reached.strides[0];
    result.second_stride = reached.strides[1];
  };
  GaitVector x = guess.vector();
  Cycle current = cycle(guess);
  result.state = guess;
  keep(current);
  if (!current.completed()) {
    result.converged = false;
    result.strides_simulated = spent_before + cycle.strides_simulated();
    result.failure = "the first guess does not complete a cycle";
    return;
  }
  GaitVector residual = current.end().vector() - x;
  const GaitMatrix identity = GaitMatrix::Identity();
  // Newton's method on F(x) = C(x) - x with F's Jacobian G from forward differences, refreshed
  // only when a step fails: after each successful step G takes Broyden's rank-one update.
  GaitMatrix residual_jacobian = GaitMatrix::Zero();
  bool have_jacobian = false;
  if (options.initial_jacobian) {
    result.jacobian = *options.initial_jacobian;
    residual_jacobian = result.jacobian - identity;
    have_jacobian = true;
  }
  auto fresh_jacobian = [&](double step) {
    if (!cycle_jacobian(cycle, x, current.end().vector(), step, result.jacobian)) return false;
    residual_jacobian = result.jacobian - identity;
    have_jacobian = true;
    return true;
  };
  // A step -G^-1 F(x), halved until it reduces the residual; false when no step did.
  auto reduce_residual = [&]() {
    const GaitVector newton_step = residual_jacobian.fullPivLu().solve(-residual);
    for (int halving = 0; halving <= options.max_halvings; ++halving) {
      const GaitVector trial = x + std::ldexp(1.0, -halving) * newton_step;
      const Cycle attempt = cycle(GaitState::from_vector(trial));
      if (!attempt.completed()) continue;
      const GaitVector trial_residual = attempt.end().vector() - trial;
      if (trial_residual.cwiseAbs().maxCoeff() < residual.cwiseAbs().maxCoeff()) {
        const GaitVector moved = trial - x;
        residual_jacobian += (trial_residual - residual - residual_jacobian * moved) * moved.transpose() / moved.squaredNorm();
        x = trial;
        current = attempt;
        residual = trial_residual;
        return true;
      }
    }
    return false;
  };
  const double h = options.difference_step;
  while (residual.cwiseAbs().maxCoeff() >= options.tolerance && result.iterations < options.max_iterations) {
    ++result.iterations;
    bool reduced = have_jacobian && reduce_residual();
    for (const double step : {h, 0.1 * h}) {
      if (reduced || over_budget()) break;
      reduced = fresh_jacobian(step) && reduce_residual();
    }
    if (!reduced) {
      result.failure = over_budget() ? "the search used up max_search_strides" : "no Newton step reduced the residual";
      break;
    }
  }
  result.state = GaitState::from_vector(x);
  keep(current);
  result.strides_simulated = spent_before + cycle.strides_simulated();
  result.residual = residual.cwiseAbs().maxCoeff();
  result.converged = result.residual < options.tolerance;
  if (!result.converged && result.failure.empty()) result.failure = "the residual did not fall below the tolerance";
}

}  // namespace detail

namespace detail {

/// newton_search for the walker of `params`, retried for a two-stride cycle from the cycle of
/// the walker with half the mass difference when it fails (nesting continuation_depth deep).
inline void search_with_continuation(const Params& params, const GaitState& guess, const FixedPointOptions& options,
                                     FixedPoint& result) {
  result.strides_per_cycle = options.strides_per_cycle == 0 ? strides_per_cycle(params) : options.strides_per_cycle;
  const CycleMap cycle(params, result.strides_per_cycle, options.stride);
  newton_search(cycle, guess, options, result);
  if (result.converged || result.strides_per_cycle != 2 || options.continuation_depth <= 0 || params.m1 == params.m2) return;
  const double mean_mass = 0.5 * (params.m1 + params.m2);
  Params halfway = params;
  halfway.m1 = 0.5 * (params.m1 + mean_mass);
  halfway.m2 = 0.5 * (params.m2 + mean_mass);
  FixedPointOptions nested = options;
  nested.strides_per_cycle = 2;
  nested.continuation_depth = options.continuation_depth - 1;
  nested.max_search_strides = options.max_search_strides - result.strides_simulated;
  FixedPoint closer;
  search_with_continuation(halfway, guess, nested, closer);
  result.strides_simulated += closer.strides_simulated;
  if (closer.converged) newton_search(cycle, closer.state, options, result);
}

}  // namespace detail

/// Searches for the fixed point of the cycle map of the walker of `params` (one stride for a
/// symmetric walker, two when m1 != m2; FixedPointOptions::strides_per_cycle) by Newton's method
/// on C(x) - x = 0 from `guess` (a forward-difference Jacobian with Broyden updates, step
/// halving), then labels a converged one stable or unstable by the Jacobian's eigenvalues there
/// (they stay zero when the search fails). A two-stride
/// search that fails is retried from the cycle of the walker with half the mass difference
/// (FixedPointOptions::continuation_depth). Throws std::invalid_argument if the params or
/// options are invalid.
inline FixedPoint find_fixed_point(const Params& params, const GaitState& guess = reference_fixed_point,
                                   const FixedPointOptions& options = {}) {
  FixedPoint result;
  detail::search_with_continuation(params, guess, options, result);
  if (!result.converged) return result;  // no fixed point to label
  const CycleMap cycle(params, result.strides_per_cycle, options.stride);
  const bool labelled = detail::central_cycle_jacobian(cycle, result.state.vector(), options.eigenvalue_difference_step, result.jacobian);
  result.strides_simulated += cycle.strides_simulated();
  if (!labelled) {
    if (result.failure.empty()) result.failure = "a perturbed cycle did not complete";
    return result;
  }
  result.eigenvalues = detail::sorted_eigenvalues(result.jacobian);
  result.stable = result.converged && result.eigenvalues.cwiseAbs().maxCoeff() < 1.0;
  return result;
}

}  // namespace partrace::robots::walker

#pragma once
/// \file
/// Following the walker's gait in a simulation: which leg is in stance, when the swing foot lands
/// ahead (a heel strike), when it touches the ramp otherwise (a scuff), and a driver that walks
/// the walker until it falls or a time or step count is reached. Units as in walker_params.hpp.

#include <partrace/robots/walker/walker_model.hpp>
#include <partrace/sim/time_stepper.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <string_view>
#include <utility>
#include <vector>

namespace partrace::robots::walker {

/// Default least angle (rad) by which a landing swing foot must lead the stance foot, measured as
/// the hip angle between the legs, for the landing to count as a heel strike. The nominal gait
/// lands at 0.26 rad; mid-swing, where scuffs happen, is near 0.
inline constexpr double default_min_strike_angle = 0.1;

/// A heel strike: the swing foot landing ahead of the stance foot.
struct HeelStrike {
  double time = 0.0;                ///< start of the mini-step in which the foot touched (sqrt(l / g))
  Leg leg = Leg::right;             ///< the leg that landed, the new stance leg
  Vector3 point = Vector3::Zero();  ///< lowest point of its foot rim then (world, l)
  double hip_height = 0.0;          ///< height of the hinge midpoint above the ramp then (l)
  double yaw = 0.0;                 ///< heading of the hinge axis then (rad, world, not mirrored)
};

/// The walker's actuation for a TimeStepper (it is passive: every generalised force is zero)
/// that follows its gait from the contact events of the feet with the ramp:
///
/// - the swing foot beginning to touch while it leads the stance foot by more than the least
///   strike angle is a heel strike, and that leg becomes the stance leg;
/// - the swing foot beginning to touch otherwise is a scuff (mid-swing, or the trailing foot
///   not yet clear after a heel strike);
/// - the stance foot ending contact while the swing foot touches hands the stance to the swing
///   leg (a heel strike if it leads by the strike angle: a foot that scuffed and stayed down).
///
/// It remembers the state at the start of every mini-step, so the state just before a heel
/// strike's impact is known. Never allocates after construction.
class GaitTracker {
 public:
  /// Follows a walker of `params` simulated in `world` (made by build_world from them), starting
  /// with `stance` in stance and its foot on the ramp.
  GaitTracker(const World& world, const Params& params, Leg stance = Leg::left, double min_strike_angle = default_min_strike_angle)
      : params_(params),
        stance_(stance),
        min_strike_angle_(min_strike_angle),
        foot_geoms_{world.collision().geom_index(left_foot_name), world.collision().geom_index(right_foot_name)},
        ramp_geom_(world.collision().geom_index(ramp_name)),
        mini_step_start_(State::neutral(world.model())),
        before_last_strike_(State::neutral(world.model())) {
    foot_touching_[index(stance)] = true;
  }

  /// The Actuation: zero forces; records the mini-step's start state and time.
  void operator()(const State& state, double time, Eigen::Ref<Eigen::VectorXd> tau) {
    tau.setZero();
    mini_step_start_.q = state.q;
    mini_step_start_.v = state.v;
    mini_step_time_ = time;
  }

  /// Follows the stance from a contact event of the stepper.
  void on_contact_event(const contact::ContactEvent& event) {
    const int foot = foot_on_ramp(event);
    if (foot < 0) return;
    const Leg leg = foot == 0 ? Leg::left : Leg::right;
    if (event.kind == contact::ContactEventKind::begin) {
      foot_touching_[foot] = true;
      if (leg == stance_) return;
      if (lead_angle_now(leg) > min_strike_angle_) {
        record_heel_strike(leg);
      } else {
        ++scuff_count_;
      }
    } else if (event.kind == contact::ContactEventKind::end) {
      foot_touching_[foot] = false;
      const Leg swing = other(stance_);
      if (leg != stance_ || !foot_touching_[index(swing)]) return;
      if (lead_angle_now(swing) > min_strike_angle_) {
        record_heel_strike(swing);
      } else {
        stance_ = swing;
      }
    }
  }

  Leg stance() const { return stance_; }                        ///< the leg now in stance
  int heel_strike_count() const { return heel_strike_count_; }  ///< heel strikes so far
  int scuff_count() const { return scuff_count_; }              ///< scuffs so far
  const HeelStrike& last_heel_strike() const { return last_strike_; }  ///< the latest heel strike
  /// The state at the start of the mini-step in which the latest heel strike's foot first touched:
  /// before its impact, the foot at most ContactSettings::margin above the ramp.
  const State& state_before_last_heel_strike() const { return before_last_strike_; }
  /// How far `leg`'s foot leads the other's (rad), as the hip angle between the legs, in `state`.
  static double lead_angle(const State& state, Leg leg) {
    return leg == Leg::right ? -state.q(hip_angle_index) : state.q(hip_angle_index);
  }

 private:
  static int index(Leg leg) { return leg == Leg::left ? 0 : 1; }

  // 0 or 1 for a left or right foot against the ramp, -1 for any other pair.
  int foot_on_ramp(const contact::ContactEvent& event) const {
    for (int foot = 0; foot < 2; ++foot) {
      if ((event.geom_a == foot_geoms_[foot] && event.geom_b == ramp_geom_) ||
          (event.geom_b == foot_geoms_[foot] && event.geom_a == ramp_geom_)) {
        return foot;
      }
    }
    return -1;
  }

  double lead_angle_now(Leg leg) const { return lead_angle(mini_step_start_, leg); }

  void record_heel_strike(Leg leg) {
    const Posture now = posture(params_, mini_step_start_);
    last_strike_ = {mini_step_time_, leg, now.foot(leg), now.hip_height, now.yaw};
    before_last_strike_.q = mini_step_start_.q;
    before_last_strike_.v = mini_step_start_.v;
    stance_ = leg;
    ++heel_strike_count_;
  }

  Params params_;
  Leg stance_;
  double min_strike_angle_;
  std::array<int, 2> foot_geoms_;         // geom indices of the left and right foot
  int ramp_geom_;
  std::array<bool, 2> foot_touching_{};   // per foot (left, right): touching the ramp, from the events
  State mini_step_start_;                 // state at the start of the current mini-step; operator()
  double mini_step_time_ = 0.0;           // its time (sqrt(l / g)); operator()
  State before_last_strike_;              // mini_step_start_ of the latest heel strike
  HeelStrike last_strike_{};
  int heel_strike_count_ = 0;
  int scuff_count_ = 0;
};

/// How a walk ended.
enum class WalkOutcome {
  walking,      ///< upright when the duration or the heel-strike count was reached
  fell,         ///< a fall by the FallCriteria
  step_failed,  ///< the stepper failed (see WalkResult::status)
};

/// The name of a walk outcome, as written in reports.
constexpr std::string_view to_string(WalkOutcome outcome) {
  switch (outcome) {
    case WalkOutcome::walking: return "walking";
    case WalkOutcome::fell: return "fell";
    case WalkOutcome::step_failed: return "step_failed";
  }
  return "unknown";
}

/// What `walk` is asked to do.
struct WalkOptions {
  double duration = 30.0;    ///< longest simulated time (sqrt(l / g))
  int max_heel_strikes = 0;  ///< stop after this many heel strikes; 0 for no limit
  FallCriteria fall{};       ///< when the walk ends in a fall
  double min_strike_angle = default_min_strike_angle;  ///< see GaitTracker (rad)
};

/// What happened in a walk.
struct WalkResult {
  WalkOutcome outcome = WalkOutcome::walking;
  double end_time = 0.0;                 ///< simulated time at the end (sqrt(l / g))
  std::vector<HeelStrike> heel_strikes;  ///< every heel strike, in order
  int scuffs = 0;                        ///< swing-foot touches that were not heel strikes
  StepStatus status = StepStatus::ok;    ///< the failing step's status when outcome is step_failed
  double max_abs_roll = 0.0;             ///< largest |roll| seen after a step (rad)
  double min_hip_height = 0.0;           ///< lowest hip height seen after a step (l)
};

/// Called after every step by `walk`; does nothing.
struct IgnoreSteps {
  /// Ignores the state at time `t`.
  void operator()(const State&, double, const GaitTracker&) const {}
};

/// Walks the walker of `params` in `world` (made by build_world from them) from `start` at time 0
/// with `stance` in stance, with steps of `time_step`, until it falls, the stepper fails,
/// `options.duration` passes or `options.max_heel_strikes` heel strikes happen. Calls
/// `observe(state, t, tracker)` after every step.
template <typename Observer = IgnoreSteps>
WalkResult walk(const World& world, const Params& params, const State& start, Leg stance, const WalkOptions& options = {},
                Observer&& observe = {}) {
  TimeStepper<> stepper(world);
  GaitTracker tracker(world, params, stance, options.min_strike_angle);
  WalkResult result;
  State state = start;
  result.min_hip_height = posture(params, state).hip_height;
  const long steps = std::lround(options.duration / time_step);
  for (long k = 0; k < steps; ++k) {
    const double t = static_cast<double>(k) * time_step;
    result.status = stepper.step(tracker, state, t, time_step);
    result.end_time = t + time_step;
    if (result.status != StepStatus::ok) {
      result.outcome = WalkOutcome::step_failed;
      result.end_time = t;
      break;
    }
    if (tracker.heel_strike_count() > static_cast<int>(result.heel_strikes.size())) {
      result.heel_strikes.push_back(tracker.last_heel_strike());
    }
    observe(std::as_const(state), result.end_time, std::as_const(tracker));
    const Balance now = balance(params, state);
    result.max_abs_roll = std::max(result.max_abs_roll, std::abs(now.roll));
    result.min_hip_height = std::min(result.min_hip_height, now.hip_height);
    if (has_fallen(now, options.fall)) {
      result.outcome = WalkOutcome::fell;
      break;
    }
    if (options.max_heel_strikes > 0 && tracker.heel_strike_count() >= options.max_heel_strikes) break;
  }
  result.scuffs = tracker.scuff_count();
  return result;
}

}  // namespace partrace::robots::walker

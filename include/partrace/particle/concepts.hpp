#pragma once
/// \file
/// What a particle's parts must provide, as C++20 concepts with `static_assert` checks whose
/// messages say what to add.
///
/// A **model** is a type with static members (a traits class):
///   - `Params`: the parameters the uncertainty perturbs (copyable);
///   - `static World build_world(const Params&)`: the robot and its environment;
///   - `static State initial_state(const Params&, const World&)`: where the trace starts (may
///     throw std::exception: the particle then ends as a numerical failure); it may return a
///     `TraceStart` instead, the state plus labels found while making it (e.g. whether the
///     particle has a stable walking cycle), which lead the trace's metrics;
///   - `static std::vector<std::string> channel_names()`: the telemetry channels;
///   - `static void record(const World&, const State&, double time, std::span<double> channels)`;
///   - `static std::optional<std::string> failure(const World&, const State&, double time)`: a
///     task failure (a fall...) ends the trace when it returns a reason;
///   - optionally `static std::vector<NamedValue> metrics(const World&, const State&, double time)`
///     measured at the end;
///   - optionally `static std::optional<std::string> failure_class(const Params& nominal, const
///     Trace&)`: the kind of a task failure, read from the finished trace's whole record (events,
///     telemetry, metrics), e.g. "finger_tap"; it leads the trace's outcome_detail
///     ("finger_tap: ball left on the table"), so summary.json carries it (if it throws, the
///     trace ends as a numerical failure with the message);
///   - optionally `static double margin(const Params& truth, const Trace&)`: the finished trace's
///     distance to failure in the model's own unit, negative exactly when it failed (the walker's
///     lowest hip height above the fall threshold), given the particle's true parameters; what
///     the rare-event searches of `search/` estimate P(margin < 0) of;
///   record, failure and metrics may instead take the particle's true `const Params&` first,
///   when they need its dimensions; and, optionally, `static void apply_command(const World&, const State&,
///     const Eigen::VectorXd& command, Eigen::Ref<Eigen::VectorXd> tau)` mapping the controller's
///     command to generalised forces (actuator saturation); without it tau = command.
///
/// A **controller** is made from the nominal `Params` only, and provides `double period() const`
/// (s; infinity for none) and `void control(const SensorReadings&, Eigen::Ref<Eigen::VectorXd>
/// command)` writing an nv-sized command.

#include <partrace/particle/sensors.hpp>
#include <partrace/particle/trace.hpp>
#include <partrace/sim/state.hpp>
#include <partrace/sim/world.hpp>

#include <concepts>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace partrace {

/// A trace's initial state with what was learnt while finding it (a model's initial_state may
/// return this instead of a State): the labels lead the trace's metrics.
struct TraceStart {
  State state;
  std::vector<NamedValue> labels;
};

/// True for the types a model's initial_state may return.
template <class T>
concept InitialStateResult = std::same_as<T, State> || std::same_as<T, TraceStart>;

/// A model a particle can simulate (see the file comment).
template <class M>
concept ParticleModel = requires(const typename M::Params& params, const World& world, const State& state, double time,
                                 std::span<double> channels) {
  requires std::copy_constructible<typename M::Params>;
  { M::build_world(params) } -> std::same_as<World>;
  { M::initial_state(params, world) } -> InitialStateResult;
  { M::channel_names() } -> std::same_as<std::vector<std::string>>;
  requires requires { M::record(world, state, time, channels); } || requires { M::record(params, world, state, time, channels); };
  requires requires {
    { M::failure(world, state, time) } -> std::same_as<std::optional<std::string>>;
  } || requires {
    { M::failure(params, world, state, time) } -> std::same_as<std::optional<std::string>>;
  };
};

namespace detail {

// The model's initial state and the labels it found on the way (none when it returns a State).
template <class M>
TraceStart trace_start(const typename M::Params& params, const World& world) {
  if constexpr (std::same_as<decltype(M::initial_state(params, world)), TraceStart>) {
    return M::initial_state(params, world);
  } else {
    return {M::initial_state(params, world), {}};
  }
}

// Calls the model's record, failure and metrics in whichever form it provides.
template <class M>
void record_channels(const typename M::Params& params, const World& world, const State& state, double time, std::span<double> channels) {
  if constexpr (requires { M::record(params, world, state, time, channels); }) {
    M::record(params, world, state, time, channels);
  } else {
    M::record(world, state, time, channels);
  }
}
template <class M>
std::optional<std::string> task_failure(const typename M::Params& params, const World& world, const State& state, double time) {
  if constexpr (requires { M::failure(params, world, state, time); }) {
    return M::failure(params, world, state, time);
  } else {
    return M::failure(world, state, time);
  }
}
template <class M>
std::vector<NamedValue> task_metrics(const typename M::Params& params, const World& world, const State& state, double time) {
  if constexpr (requires { M::metrics(params, world, state, time); }) {
    return M::metrics(params, world, state, time);
  } else if constexpr (requires { M::metrics(world, state, time); }) {
    return M::metrics(world, state, time);
  } else {
    return {};
  }
}

template <class M>
void classify_failure(const typename M::Params& nominal, Trace& trace) {
  if constexpr (requires { M::failure_class(nominal, trace); }) {
    if (trace.outcome != Outcome::failure) return;
    if (const std::optional<std::string> kind = M::failure_class(nominal, trace)) trace.outcome_detail = *kind + ": " + trace.outcome_detail;
  }
}

}  // namespace detail

/// A model that declares a margin (see the file comment).
template <class M>
concept HasMargin = requires(const typename M::Params& truth, const Trace& trace) {
  { M::margin(truth, trace) } -> std::same_as<double>;
};

/// A controller for model M: made from the nominal Params, with a period and a control law.
template <class C, class M>
concept ParticleController = std::constructible_from<C, const typename M::Params&> &&
                             requires(C& controller, const C& constant, const SensorReadings& readings, Eigen::Ref<Eigen::VectorXd> command) {
                               { constant.period() } -> std::convertible_to<double>;
                               { controller.control(readings, command) };
                             };

/// Checks ParticleModel<M> member by member so that a misuse names what is missing.
template <class M>
consteval bool check_particle_model() {
  static_assert(requires { typename M::Params; }, "a particle model needs a nested `Params` type: the parameters the uncertainty perturbs");
  static_assert(requires(const typename M::Params& p) {
    { M::build_world(p) } -> std::same_as<World>;
  }, "a particle model needs `static World build_world(const Params&)` that builds the robot and its environment");
  static_assert(requires(const typename M::Params& p, const World& w) {
    { M::initial_state(p, w) } -> InitialStateResult;
  }, "a particle model needs `static State initial_state(const Params&, const World&)` (or one returning a "
     "TraceStart): where a trace starts");
  static_assert(requires {
    { M::channel_names() } -> std::same_as<std::vector<std::string>>;
  }, "a particle model needs `static std::vector<std::string> channel_names()` naming its telemetry channels");
  static_assert(requires(const typename M::Params& p, const World& w, const State& x, double t, std::span<double> c) {
    requires requires { M::record(w, x, t, c); } || requires { M::record(p, w, x, t, c); };
  }, "a particle model needs `static void record([const Params&,] const World&, const State&, double time, "
     "std::span<double> channels)`");
  static_assert(requires(const typename M::Params& p, const World& w, const State& x, double t) {
    requires requires {
      { M::failure(w, x, t) } -> std::same_as<std::optional<std::string>>;
    } || requires {
      { M::failure(p, w, x, t) } -> std::same_as<std::optional<std::string>>;
    };
  }, "a particle model needs `static std::optional<std::string> failure([const Params&,] const World&, const State&, "
     "double time)`; return std::nullopt while the task goes on");
  static_assert(!requires { &M::margin; } || HasMargin<M>,
                "a particle model's optional margin must be `static double margin(const Params& truth, const Trace&)`: the "
                "distance to failure, negative when the trace failed");
  return ParticleModel<M>;
}

/// Checks ParticleController<C, M> so that a misuse names what is missing.
template <class C, class M>
consteval bool check_particle_controller() {
  static_assert(std::constructible_from<C, const typename M::Params&>,
                "a controller must be constructible from the model's nominal `const Params&` (it never sees the true ones)");
  static_assert(requires(const C& c) {
    { c.period() } -> std::convertible_to<double>;
  }, "a controller needs `double period() const`: its control period in seconds");
  static_assert(requires(C& c, const SensorReadings& r, Eigen::Ref<Eigen::VectorXd> u) { c.control(r, u); },
                "a controller needs `void control(const SensorReadings&, Eigen::Ref<Eigen::VectorXd> command)`");
  return ParticleController<C, M>;
}

/// The controller of a passive robot: never acts.
struct PassiveController {
  template <typename Params>
  explicit PassiveController(const Params&) {}
  /// No control iterations.
  double period() const { return std::numeric_limits<double>::infinity(); }
  /// Writes nothing (the command stays zero).
  void control(const SensorReadings&, Eigen::Ref<Eigen::VectorXd>) {}
};

}  // namespace partrace

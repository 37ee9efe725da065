#pragma once
/// \file
/// What a particle's parts must provide, as C++20 concepts with `static_assert` checks whose
/// messages say what to add. An optional hook (metrics, failure_class, apply_command, margin) is found by
/// its name: a member of that name with another signature is an error saying the expected one.
///
/// A **model** is a type with static members (a traits class):
///   - `Params`: the parameters the uncertainty perturbs (copyable);
///   - `static World build_world(const Params&)`: the robot and its environment;
///   - `static State initial_state(const Params&, const World&)`: where the trace starts (may
///     throw std::exception: the particle then ends as a numerical failure); it may return a
///     `TraceStart` instead, the state plus labels found while making it (e.g. whether the
///     particle has a stable walking cycle), which lead the trace's metrics;
///   - its telemetry: `static void record(const World&, const State&, double time,
///     TelemetryChannels& channels)` calling `channels.add("name", value)` per channel
///     (particle/telemetry_channels.hpp), or a `static std::vector<std::string> channel_names()`
///     with `static void record(const World&, const State&, double time, std::span<double>
///     channels)` writing them in that order;
///   - `static std::optional<std::string> failure(const World&, const State&, double time)`: a
///     task failure (a fall...) ends the trace when it returns a reason;
///   - optionally `static std::vector<NamedValue> metrics(const World&, const State&, double time)`
///     measured at the end;
///   - optionally `static std::optional<std::string> failure_class(const Params& nominal, const
///     Trace&)`: the kind of a task failure, read from the finished trace's whole record (events,
///     telemetry, metrics), e.g. "finger_tap"; it leads the trace's outcome_detail
///     ("finger_tap: ball left on the table"), so summary.json carries it (a std::runtime_error
///     it throws ends the trace as a numerical failure; a std::logic_error stops the run);
///   - optionally `static constexpr double time_step`: the step (s, or the model's time unit) the
///     model is discretised at, when its initial_state depends on it (the walker's fixed-point
///     search finds the cycle of the walker stepped at that step); a Particle then refuses
///     ParticleOptions with another time_step, so the step has one source;
///   - optionally `static double margin(const Params& truth, const Trace&)`: the finished trace's
///     distance to failure in the model's own unit, negative exactly when it failed (the walker's
///     lowest hip height above the fall threshold), given the particle's true parameters; what
///     the rare-event searches of `search/` estimate P(margin < 0) of;
///   record, failure and metrics may instead take the particle's true `const Params&` first,
///   when they need its dimensions, and a `const Kinematics&` (particle/kinematics.hpp) in place
///   of the `const State&`, when they need body poses or point positions: the particle computes
///   them once per state in a workspace it owns, e.g. `static std::optional<std::string>
///   failure(const Params&, const World&, const Kinematics& x, double time)` reading
///   `x.pose("hand")` and `x.state().q`; and, optionally, `static void apply_command([const Params&,] const World&,
///     const State&, const Eigen::VectorXd& command, Eigen::Ref<Eigen::VectorXd> tau)` mapping the
///     controller's command to generalised forces (actuator saturation, or the true actuators of an
///     imported model when it takes the particle's true Params); without it tau = command.
///
/// A **controller** is made from the nominal `Params` only, and provides `double period() const`
/// (s; infinity for none) and `void control(const SensorReadings&, Eigen::Ref<Eigen::VectorXd>
/// command)` writing an nv-sized command.

#include <partrace/particle/kinematics.hpp>
#include <partrace/particle/sensors.hpp>
#include <partrace/particle/telemetry_channels.hpp>
#include <partrace/particle/trace.hpp>
#include <partrace/sim/state.hpp>
#include <partrace/sim/world.hpp>

#include <concepts>
#include <optional>
#include <span>
#include <string>
#include <utility>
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

/// The requirements on a model and a controller, one concept each. ParticleModel and
/// ParticleController are their conjunctions; check_particle_model and check_particle_controller
/// assert them one by one with a sentence saying what to write; the particle calls the hooks
/// through the same concepts.
namespace requirement {

template <class M>
concept HasParams = requires { typename M::Params; } && std::copy_constructible<typename M::Params>;

template <class M>
concept BuildsWorld = requires(const typename M::Params& p) {
  { M::build_world(p) } -> std::same_as<World>;
};

template <class M>
concept HasInitialState = requires(const typename M::Params& p, const World& w) {
  { M::initial_state(p, w) } -> InitialStateResult;
};

template <class M>
concept NamesChannels = requires {
  { M::channel_names() } -> std::same_as<std::vector<std::string>>;
};

/// The argument forms of a hook called on a state (record, failure, metrics), most specific first:
/// with the particle's true Params first or without, and with the state's Kinematics or the bare State.
enum class StateHookForm { none, params_kinematics, params_state, kinematics, state };

/// The form in which `Hook` (one of the callers below) accepts a state hook's arguments followed by `Extra`.
template <class Hook, class P, class... Extra>
consteval StateHookForm state_hook_form() {
  if constexpr (std::invocable<const Hook&, const P&, const World&, const Kinematics&, double, Extra...>) {
    return StateHookForm::params_kinematics;
  } else if constexpr (std::invocable<const Hook&, const P&, const World&, const State&, double, Extra...>) {
    return StateHookForm::params_state;
  } else if constexpr (std::invocable<const Hook&, const World&, const Kinematics&, double, Extra...>) {
    return StateHookForm::kinematics;
  } else if constexpr (std::invocable<const Hook&, const World&, const State&, double, Extra...>) {
    return StateHookForm::state;
  } else {
    return StateHookForm::none;
  }
}

// Callers of the model's hooks by name, so that one form search serves every hook.
template <class M>
struct RecordCaller {
  template <class Model = M, class... Args>  // Model: a missing hook is a substitution failure, not an error
  auto operator()(Args&&... args) const -> decltype(Model::record(std::forward<Args>(args)...)) {
    return Model::record(std::forward<Args>(args)...);
  }
};
template <class M>
struct FailureCaller {
  template <class Model = M, class... Args>  // Model: a missing hook is a substitution failure, not an error
  auto operator()(Args&&... args) const -> decltype(Model::failure(std::forward<Args>(args)...)) {
    return Model::failure(std::forward<Args>(args)...);
  }
};
template <class M>
struct MetricsCaller {
  template <class Model = M, class... Args>  // Model: a missing hook is a substitution failure, not an error
  auto operator()(Args&&... args) const -> decltype(Model::metrics(std::forward<Args>(args)...)) {
    return Model::metrics(std::forward<Args>(args)...);
  }
};

/// True when M's hook (called through `Hook`) takes the state in one of its forms, followed by `Extra`.
template <class M, class Hook, class... Extra>
concept TakesState = state_hook_form<Hook, typename M::Params, Extra...>() != StateHookForm::none;

template <class M>
concept Records = TakesState<M, RecordCaller<M>, std::span<double>>;
template <class M>
concept RecordsNamed = TakesState<M, RecordCaller<M>, TelemetryChannels&>;

/// Telemetry named where it is written, or a list of names and a record in that order.
template <class M>
concept HasTelemetry = RecordsNamed<M> || (NamesChannels<M> && Records<M>);

}  // namespace requirement

namespace detail {

// Calls `hook` with the arguments of its form (requirement::state_hook_form): the true `params`
// when it takes them, and the kinematics view `x` or its bare state.
template <class Hook, class P, class... Extra>
decltype(auto) call_state_hook(const Hook& hook, const P& params, const World& world, const Kinematics& x, double time, Extra&&... extra) {
  constexpr requirement::StateHookForm form = requirement::state_hook_form<Hook, P, Extra...>();
  if constexpr (form == requirement::StateHookForm::params_kinematics) {
    return hook(params, world, x, time, std::forward<Extra>(extra)...);
  } else if constexpr (form == requirement::StateHookForm::params_state) {
    return hook(params, world, x.state(), time, std::forward<Extra>(extra)...);
  } else if constexpr (form == requirement::StateHookForm::kinematics) {
    return hook(world, x, time, std::forward<Extra>(extra)...);
  } else {
    return hook(world, x.state(), time, std::forward<Extra>(extra)...);
  }
}

}  // namespace detail

namespace requirement {

/// True when M's hook (called through `Hook`) takes the state in one of its forms and returns `Result`.
template <class M, class Hook, class Result>
concept StateHookReturning = TakesState<M, Hook> && requires(const typename M::Params& p, const World& w, const Kinematics& x, double t) {
  { detail::call_state_hook(Hook{}, p, w, x, t) } -> std::same_as<Result>;
};

template <class M>
concept HasFailure = StateHookReturning<M, FailureCaller<M>, std::optional<std::string>>;

// Optional hooks: a model without a member of the hook's name is fine; one with the name must
// provide the hook's signature (a near miss would otherwise be silently never called).
template <class M>
concept NamesMetrics = requires { &M::metrics; };
template <class M>
concept HasMetrics = StateHookReturning<M, MetricsCaller<M>, std::vector<NamedValue>>;

template <class M>
concept NamesFailureClass = requires { &M::failure_class; };
template <class M>
concept HasFailureClass = requires(const typename M::Params& nominal, const Trace& trace) {
  { M::failure_class(nominal, trace) } -> std::same_as<std::optional<std::string>>;
};

template <class M>
concept NamesApplyCommand = requires { &M::apply_command; };
template <class M>
concept ApplyCommandWithParams = requires(const typename M::Params& p, const World& w, const State& x,
                                          const Eigen::VectorXd& command, Eigen::Ref<Eigen::VectorXd> tau) {
  { M::apply_command(p, w, x, command, tau) } -> std::same_as<void>;
};
template <class M>
concept HasApplyCommand = ApplyCommandWithParams<M> || requires(const World& w, const State& x, const Eigen::VectorXd& command,
                                                                 Eigen::Ref<Eigen::VectorXd> tau) {
  { M::apply_command(w, x, command, tau) } -> std::same_as<void>;
};

/// A model that fixes the simulation step (see the file comment).
template <class M>
concept FixesTimeStep = requires {
  { M::time_step } -> std::convertible_to<double>;
};

template <class M>
concept NamesMargin = requires { &M::margin; };
template <class M>
concept HasMargin = requires(const typename M::Params& truth, const Trace& trace) {
  { M::margin(truth, trace) } -> std::same_as<double>;
};

/// An optional hook: absent (no member of its name), or present with its signature.
template <bool named, bool well_formed>
inline constexpr bool optional_hook = !named || well_formed;

template <class M>
concept HooksWellFormed = optional_hook<NamesMetrics<M>, HasMetrics<M>> &&
                          optional_hook<NamesFailureClass<M>, HasFailureClass<M>> &&
                          optional_hook<NamesApplyCommand<M>, HasApplyCommand<M>> && optional_hook<NamesMargin<M>, HasMargin<M>>;

template <class C, class M>
concept BuiltFromNominal = std::constructible_from<C, const typename M::Params&>;
template <class C>
concept HasPeriod = requires(const C& c) {
  { c.period() } -> std::convertible_to<double>;
};
template <class C>
concept Controls = requires(C& c, const SensorReadings& r, Eigen::Ref<Eigen::VectorXd> u) { c.control(r, u); };

}  // namespace requirement

/// A model that declares a margin (see the file comment): what the searches of search/ need.
template <class M>
concept HasMargin = requirement::HasMargin<M>;

/// A model a particle can simulate (see the file comment).
template <class M>
concept ParticleModel = requirement::HasParams<M> && requirement::BuildsWorld<M> && requirement::HasInitialState<M> &&
                        requirement::HasTelemetry<M> && requirement::HasFailure<M> &&
                        requirement::HooksWellFormed<M>;

/// A controller for model M: made from the nominal Params, with a period and a control law.
template <class C, class M>
concept ParticleController = requirement::BuiltFromNominal<C, M> && requirement::HasPeriod<C> && requirement::Controls<C>;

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

// Calls the model's record in whichever form it provides, writing `channels` (named `names`).
template <class M>
void record_channels(const typename M::Params& params, const World& world, const Kinematics& x, double time,
                     std::span<const std::string> names, std::span<double> channels) {
  if constexpr (requirement::RecordsNamed<M>) {
    TelemetryChannels writer = TelemetryChannels::writing(names, channels);
    call_state_hook(requirement::RecordCaller<M>{}, params, world, x, time, writer);
    writer.check_complete();
  } else {
    call_state_hook(requirement::RecordCaller<M>{}, params, world, x, time, channels);
  }
}

// The model's telemetry channel names: its channel_names(), or the names its record adds at the
// start of a trace of `params` in `world`.
template <class M>
std::vector<std::string> channel_names(const typename M::Params& params, const World& world) {
  if constexpr (requirement::RecordsNamed<M>) {
    std::vector<std::string> names;
    TelemetryChannels declaring = TelemetryChannels::declaring(names);
    const State start = trace_start<M>(params, world).state;
    KinematicsWorkspace kinematics(world);
    call_state_hook(requirement::RecordCaller<M>{}, params, world, kinematics.of(start), 0.0, declaring);
    return names;
  } else {
    return M::channel_names();
  }
}
template <class M>
std::optional<std::string> task_failure(const typename M::Params& params, const World& world, const Kinematics& x, double time) {
  return call_state_hook(requirement::FailureCaller<M>{}, params, world, x, time);
}
template <class M>
std::vector<NamedValue> task_metrics(const typename M::Params& params, const World& world, const Kinematics& x, double time) {
  if constexpr (requirement::HasMetrics<M>) {
    return call_state_hook(requirement::MetricsCaller<M>{}, params, world, x, time);
  } else {
    return {};
  }
}

template <class M>
void classify_failure(const typename M::Params& nominal, Trace& trace) {
  if constexpr (requirement::HasFailureClass<M>) {
    if (trace.outcome != Outcome::failure) return;
    if (const std::optional<std::string> kind = M::failure_class(nominal, trace)) trace.outcome_detail = *kind + ": " + trace.outcome_detail;
  }
}

// The generalised forces of `command`: the model's actuators (with the particle's true `params`
// when it takes them) when it has apply_command, else the command itself.
template <class M>
void apply_command(const typename M::Params& params, const World& world, const State& state, const Eigen::VectorXd& command,
                   Eigen::Ref<Eigen::VectorXd> tau) {
  if constexpr (requirement::ApplyCommandWithParams<M>) {
    M::apply_command(params, world, state, command, tau);
  } else if constexpr (requirement::HasApplyCommand<M>) {
    M::apply_command(world, state, command, tau);
  } else {
    tau = command;
  }
}

}  // namespace detail

/// Asserts each requirement of ParticleModel<M> with a sentence saying what to add or fix. Use
/// as `static_assert((check_particle_model<M>(), true))`: the messages come from inside.
template <class M>
consteval void check_particle_model() {
  static_assert(requirement::HasParams<M>,
                "a particle model needs a nested, copyable `Params` type: the parameters the uncertainty perturbs");
  if constexpr (requirement::HasParams<M>) {
    static_assert(requirement::BuildsWorld<M>,
                  "a particle model needs `static World build_world(const Params&)` that builds the robot and its environment");
    static_assert(requirement::HasInitialState<M>,
                  "a particle model needs `static State initial_state(const Params&, const World&)` (or one returning a "
                  "TraceStart): where a trace starts");
    static_assert(requirement::HasTelemetry<M>,
                  "a particle model needs `static void record([const Params&,] const World&, const State&, double time, "
                  "TelemetryChannels& channels)` adding each telemetry channel by name, or `static std::vector<std::string> "
                  "channel_names()` with `static void record([const Params&,] const World&, const State&, double time, "
                  "std::span<double> channels)` writing them in that order (or any of these with `const Kinematics&` in "
                  "place of the State)");
    static_assert(requirement::HasFailure<M>,
                  "a particle model needs `static std::optional<std::string> failure([const Params&,] const World&, const "
                  "State&, double time)` (or one with `const Kinematics&` in place of the State); return std::nullopt "
                  "while the task goes on");
    static_assert(requirement::optional_hook<requirement::NamesMetrics<M>, requirement::HasMetrics<M>>,
                  "the model's `metrics` must be `static std::vector<NamedValue> metrics([const Params&,] const World&, "
                  "const State&, double time)` (or one with `const Kinematics&` in place of the State); with another "
                  "signature it would never be called");
    static_assert(requirement::optional_hook<requirement::NamesFailureClass<M>, requirement::HasFailureClass<M>>,
                  "the model's `failure_class` must be `static std::optional<std::string> failure_class(const Params& "
                  "nominal, const Trace&)`; with another signature it would never be called");
    static_assert(requirement::optional_hook<requirement::NamesApplyCommand<M>, requirement::HasApplyCommand<M>>,
                  "the model's `apply_command` must be `static void apply_command([const Params&,] const World&, const "
                  "State&, const Eigen::VectorXd& command, Eigen::Ref<Eigen::VectorXd> tau)`; with another signature it "
                  "would never be called and tau would be the raw command");
    static_assert(requirement::optional_hook<requirement::NamesMargin<M>, requirement::HasMargin<M>>,
                  "the model's `margin` must be `static double margin(const Params& truth, const Trace&)`: the distance "
                  "to failure, negative when the trace failed; with another signature no search could use it");
  }
}

/// Asserts each requirement of ParticleController<C, M> with a sentence saying what to add; use
/// as check_particle_model.
template <class C, class M>
consteval void check_particle_controller() {
  static_assert(requirement::BuiltFromNominal<C, M>,
                "a controller must be constructible from the model's nominal `const Params&` (it never sees the true ones)");
  static_assert(requirement::HasPeriod<C>, "a controller needs `double period() const`: its control period in seconds");
  static_assert(requirement::Controls<C>,
                "a controller needs `void control(const SensorReadings&, Eigen::Ref<Eigen::VectorXd> command)`");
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

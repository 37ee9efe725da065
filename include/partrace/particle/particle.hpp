#pragma once
/// \file
/// `Particle<Model, Distributions, Controller>`: one sampled robot traced from start to end.
///
/// For particle `index` of an ensemble seeded with `seed`:
///   true Params = distributions.sample(stream(seed, index, parameters), nominal)
///   World = Model::build_world(true Params); State = Model::initial_state(true Params, World)
///   Controller made from the nominal Params (it never sees the true ones)
///   loop until the duration or Model::failure:
///     at every control period: noisy sensors -> controller -> command, which takes effect after
///     the lag plus a jitter re-drawn every iteration; steps are cut at those times exactly
///     record telemetry every telemetry period, and every contact event
/// The trace depends only on (seed, index, configuration): never on threads or scheduling.

#include <partrace/compilation.hpp>
#include <partrace/particle/concepts.hpp>
#include <partrace/particle/control_lag.hpp>
#include <partrace/particle/pose_recorder.hpp>
#include <partrace/sampling/concepts.hpp>
#include <partrace/sampling/random_stream.hpp>
#include <partrace/sim/time_stepper.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <optional>
#include <span>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace partrace {

/// How a particle is traced. Times in seconds.
struct ParticleOptions {
  double duration = 10.0;          ///< simulated time of a full trace
  double time_step = 1e-3;         ///< largest physics step
  double telemetry_period = 0.01;  ///< decimation of the telemetry channels
  SensorNoise sensor_noise;        ///< per-read sensor noise
  ControlLag control_lag;          ///< delay and per-iteration jitter of commands
  bool nominal_first = false;      ///< particle 0 is the unperturbed nominal robot, as the paper compares with it
  int command_capacity = 64;       ///< commands that may be in flight at once
  int event_capacity = 512;        ///< contact events reserved up front (about 45 kB); a trace with more grows its buffer (allocating)
  bool record_poses = true;        ///< record every body's pose for the replay (Trace::poses)
  /// Period of the recorded poses (s): every n-th telemetry sample, n = max(1, floor(pose_period /
  /// telemetry_period)), and the end state; the default gives a replay of about 30 frames a second.
  double pose_period = 1.0 / 30.0;

  /// Throws std::invalid_argument naming the first field out of range.
  void validate() const;

  static constexpr double max_duration = 1e6;            ///< s, longest trace
  static constexpr double min_time_step = 1e-6;          ///< s, shortest physics step
  static constexpr double max_time_step = 0.02;          ///< s, longest physics step
  static constexpr double max_telemetry_samples = 1e7;   ///< telemetry rows one trace may record
};

/// One particle type: a model, the distributions of its uncertain parameters, and a controller.
/// `Distributions` may be given as `decltype(set)` of a `constexpr auto set`: cv-qualifiers are dropped.
/// `Solver` is the stepper's contact solver (e.g. contact::LemkeContactSolver alone for
/// validation runs against the reference).
template <class Model, class Distributions, class Controller, contact::ContactSolver Solver = contact::DefaultContactSolver>
class Particle {
  using distributions_type = std::remove_cvref_t<Distributions>;
  // The messages come from inside the checks; these asserts cannot fail themselves.
  static_assert((check_particle_model<Model>(), true));
  static_assert((sampling::check_parameter_distributions<distributions_type, typename Model::Params>(), true));
  static_assert((check_particle_controller<Controller, Model>(), true));

 public:
  using model_type = Model;                     ///< the model
  using params_type = typename Model::Params;   ///< its parameters
  using controller_type = Controller;           ///< the controller
  using solver_type = Solver;                   ///< the contact solver

  /// A particle type perturbing `nominal` with `distributions`. Throws std::invalid_argument when
  /// the options are bad, when the nominal model cannot be built, or when the control lag spans
  /// more control periods than `options.command_capacity` commands can hold: such mistakes stop
  /// the experiment before any particle runs instead of failing every particle; and when the
  /// model fixes its time_step (particle/concepts.hpp) and `options.time_step` is another.
  Particle(distributions_type distributions, params_type nominal, ParticleOptions options)
      : distributions_(std::move(distributions)), nominal_(std::move(nominal)), options_(options) {
    options_.validate();
    if constexpr (requirement::FixesTimeStep<Model>) {
      if (options_.time_step != static_cast<double>(Model::time_step)) {
        std::ostringstream message;
        message << "ParticleOptions: time_step = " << options_.time_step << ", but the model is discretised at its time_step = "
                << static_cast<double>(Model::time_step) << " (its initial states are found with that step); set time_step to the model's";
        throw std::invalid_argument(message.str());
      }
    }
    const World nominal_world = Model::build_world(nominal_);
    channel_names_ = detail::channel_names<Model>(nominal_, nominal_world);
    const double period = Controller(nominal_).period();
    if (std::isfinite(period) && period > 0.0) {
      const double lag = options_.control_lag.delay + options_.control_lag.jitter;
      const double in_flight = std::floor(lag / period) + 2.0;
      if (in_flight > static_cast<double>(options_.command_capacity)) {
        std::ostringstream message;
        message << "ParticleOptions: control_lag (delay " << options_.control_lag.delay << " s + jitter "
                << options_.control_lag.jitter << " s) spans " << lag / period << " control periods of " << period
                << " s, so up to " << in_flight << " commands are in flight; command_capacity is "
                << options_.command_capacity << " (raise it to at least " << in_flight << ")";
        throw std::invalid_argument(message.str());
      }
    } else if (!(period == std::numeric_limits<double>::infinity())) {
      std::ostringstream message;
      message << "the controller's period() must be positive (s) or infinity for none, got " << period;
      throw std::invalid_argument(message.str());
    }
  }

  const params_type& nominal() const { return nominal_; }       ///< the nominal (expected) parameters
  const ParticleOptions& options() const { return options_; }   ///< tracing options
  const distributions_type& distributions() const { return distributions_; }  ///< the uncertainty

  /// The true parameters of particle `index` of an ensemble seeded with `seed`.
  params_type true_parameters(std::uint64_t seed, std::size_t index) const {
    if (options_.nominal_first && index == 0) return nominal_;
    sampling::RandomStream stream(seed, index, sampling::StreamId::parameters);
    return distributions_.sample(stream, nominal_);
  }

  /// Traces particle `index`. Never throws for a numerical problem: a sampled model that cannot
  /// be built or started, a non-finite state or a contact-solver failure ends the trace as
  /// Outcome::numerical_failure. A programming error met while simulating (a std::logic_error,
  /// e.g. from a hook or the controller) is no numerical failure: it is thrown on, naming the
  /// particle, and stops the ensemble.
  Trace run(std::uint64_t seed, std::size_t index) const { return run(true_parameters(seed, index), seed, index); }

  /// Traces particle `index` with the true parameters `truth` in place of its sampled ones, e.g. a
  /// diverging particle's with one parameter moved back toward nominal to see whether that one made
  /// it diverge. The controller is still made from the nominal parameters, and the sensor noise and
  /// lag jitter are those of (seed, index), so `run(true_parameters(seed, index), seed, index)` is
  /// `run(seed, index)` bit for bit.
  Trace run(const params_type& truth, std::uint64_t seed, std::size_t index) const {
    const auto start = std::chrono::steady_clock::now();
    Trace trace;
    trace.index = index;
    trace.parameters = distributions_.values(truth);
    trace.telemetry.channel_names = channel_names_;
    std::optional<World> world;
    TraceStart start_state;
    try {
      world.emplace(Model::build_world(truth));
      start_state = detail::trace_start<Model>(truth, *world);
      validate_state(world->model(), start_state.state, "the model's initial state");
    } catch (const std::exception& error) {
      trace.outcome = Outcome::numerical_failure;
      trace.outcome_detail = std::string("the sampled model could not be built or started: ") + error.what();
    }
    if (world) {
      trace.metrics = std::move(start_state.labels);
      try {
        simulate(truth, *world, start_state.state, seed, index, trace);
        detail::classify_failure<Model>(nominal_, trace);
      } catch (const std::logic_error& error) {
        throw std::logic_error("particle " + std::to_string(index) + ": " + error.what());
      } catch (const std::exception& error) {
        trace.outcome = Outcome::numerical_failure;
        trace.outcome_detail = error.what();
      }
    }
    trace.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return trace;
  }

 private:
  // Records events by index (names are attached once the loop ends, so the loop builds no
  // strings), and applies the active command as generalised forces.
  struct Plant {
    const params_type& truth;
    const World& world;
    const CommandPipeline& commands;
    std::vector<contact::ContactEvent>& events;
    void operator()(const State& x, double, Eigen::Ref<Eigen::VectorXd> tau) {
      detail::apply_command<Model>(truth, world, x, commands.active(), tau);
    }
    void on_contact_event(const contact::ContactEvent& event) { events.push_back(event); }
  };

  // The trace's events, named, from the loop's index-only records.
  static void name_events(const World& world, const std::vector<contact::ContactEvent>& events, Trace& trace) {
    trace.events.reserve(trace.events.size() + events.size());
    for (const contact::ContactEvent& event : events) {
      trace.events.push_back({event.time, event.kind, world.geom_name(event.geom_a), world.geom_name(event.geom_b),
                              world.body_name(event.body_a), world.body_name(event.body_b), event.point, event.normal, event.impulse});
    }
  }

  void simulate(const params_type& truth, const World& world, State& state, std::uint64_t seed, std::size_t index, Trace& trace) const {
    const int nv = world.model().nv;
    Controller controller(nominal_);
    TimeStepper<Solver> stepper(world);
    KinematicsWorkspace kinematics(world);
    SensorSuite sensors(world, options_.sensor_noise);
    CommandPipeline commands(nv, options_.command_capacity);
    sampling::RandomStream noise_stream(seed, index, sampling::StreamId::sensor_noise);
    sampling::RandomStream jitter_stream(seed, index, sampling::StreamId::control_jitter);
    std::vector<contact::ContactEvent> events;
    events.reserve(static_cast<std::size_t>(options_.event_capacity));
    Plant plant{truth, world, commands, events};
    Eigen::VectorXd command = Eigen::VectorXd::Zero(nv);
    std::vector<double> geom_impulse(world.collision().geom_count(), 0.0);
    std::vector<double> channels(trace.telemetry.channel_count(), 0.0);
    const std::size_t expected_samples = static_cast<std::size_t>(options_.duration / options_.telemetry_period) + 2;
    trace.telemetry.times.reserve(expected_samples);
    trace.telemetry.values.reserve(expected_samples * channels.size());
    const double samples_per_pose = std::min(options_.pose_period / options_.telemetry_period, ParticleOptions::max_telemetry_samples);
    const long pose_stride = std::max(1L, static_cast<long>(std::floor(samples_per_pose + 1e-9)));
    std::optional<detail::PoseRecorder> poses;
    if (options_.record_poses) poses.emplace(world, trace.poses, expected_samples / static_cast<std::size_t>(pose_stride) + 2);

    const double period = controller.period();
    const bool controlled = std::isfinite(period) && period > 0.0;
    const double duration = options_.duration;
    // Times are computed as multiples of their periods, so no drift accumulates.
    long control_iteration = 0;
    long sample_index = 0;
    double last_step = 0.0;
    double time = 0.0;
    auto next_control = [&] { return controlled ? static_cast<double>(control_iteration) * period : std::numeric_limits<double>::infinity(); };
    auto next_sample = [&] { return static_cast<double>(sample_index) * options_.telemetry_period; };
    const double resolution = 1e-12 * std::max(1.0, duration);
    // The events recorded so far are named on every way out, an exception from a model hook too.
    try {
      while (true) {
        const Kinematics now = kinematics.of(state);  // computed only if a hook reads it
        if (next_sample() <= time + resolution) {
          detail::record_channels<Model>(truth, world, now, time, channel_names_, std::span<double>(channels));
          trace.telemetry.times.push_back(time);
          trace.telemetry.values.insert(trace.telemetry.values.end(), channels.begin(), channels.end());
          if (poses && sample_index % pose_stride == 0) poses->record(state, time);
          ++sample_index;
        }
        if (std::optional<std::string> reason = detail::task_failure<Model>(truth, world, now, time)) {
          trace.outcome = Outcome::failure;
          trace.outcome_detail = *reason;
          break;
        }
        if (time >= duration - resolution) break;
        if (next_control() <= time + resolution) {
          stepper.normal_impulse_per_geom(geom_impulse);
          const SensorReadings& readings =
              sensors.read(world, state, time, last_step, [&](int geom) { return geom_impulse[geom]; }, noise_stream);
          command.setZero();
          controller.control(readings, command);
          commands.push(command, time, options_.control_lag, jitter_stream);
          ++control_iteration;
        }
        commands.release(time + resolution);
        const double until = std::min({time + options_.time_step, duration, next_control(), next_sample(), commands.next_release()});
        const double h = std::max(until - time, resolution);
        const StepStatus status = stepper.step(plant, state, time, h);
        if (status != StepStatus::ok) {
          trace.outcome = Outcome::numerical_failure;
          trace.outcome_detail = std::string(to_string(status)) + ": " + stepper.failure_detail();
          break;
        }
        last_step = h;
        time = until;
      }
    } catch (...) {
      name_events(world, events, trace);
      throw;
    }
    name_events(world, events, trace);
    if (poses && trace.poses.times.back() < time) poses->record(state, time);
    trace.end_time = time;
    trace.final_state.assign(state.q.data(), state.q.data() + state.q.size());
    trace.final_state.insert(trace.final_state.end(), state.v.data(), state.v.data() + state.v.size());
    std::vector<NamedValue> final_metrics = detail::task_metrics<Model>(truth, world, kinematics.of(state), time);
    trace.metrics.insert(trace.metrics.end(), final_metrics.begin(), final_metrics.end());
  }

  distributions_type distributions_;
  params_type nominal_;
  ParticleOptions options_;
  std::vector<std::string> channel_names_;  // the model's telemetry channels, learnt from the nominal model
};

}  // namespace partrace

#ifndef PARTRACE_SEPARATE_COMPILATION
#include <partrace/particle/impl/particle.ipp>
#endif

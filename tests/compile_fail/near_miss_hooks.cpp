// Models whose optional hooks have a near-miss signature: each must stop the compilation with the
// sentence on its `expect:` line (tests/compile_fail/expect_errors.cmake checks them all in one
// compiler run). This file must not compile.
#include <partrace/particle/particle.hpp>
#include <partrace/sampling/distribution_set.hpp>

using namespace partrace;

namespace {

// A valid model; each bad one below adds one near-miss hook to it.
struct Valid {
  struct Params {
    double mass = 1.0;
  };
  static World build_world(const Params&);
  static State initial_state(const Params&, const World&);
  static std::vector<std::string> channel_names() { return {}; }
  static void record(const World&, const State&, double, std::span<double>) {}
  static std::optional<std::string> failure(const World&, const State&, double) { return std::nullopt; }
};

// expect: the model's `metrics` must be `static std::vector<NamedValue> metrics([const Params&,] const World&, const State&, double time)`
struct MetricsWithoutTime : Valid {
  static std::vector<NamedValue> metrics(const World&, const State&) { return {}; }
};

// expect: the model's `failure_class` must be `static std::optional<std::string> failure_class(const Params& nominal, const Trace&)`
struct NonStaticFailureClass : Valid {
  std::optional<std::string> failure_class(const Params&, const Trace&) const { return std::nullopt; }
};

// expect: the model's `apply_command` must be `static void apply_command([const Params&,] const World&, const State&, const Eigen::VectorXd& command, Eigen::Ref<Eigen::VectorXd> tau)`
struct ApplyCommandWithoutWorld : Valid {
  static void apply_command(const State&, const Eigen::VectorXd&, Eigen::Ref<Eigen::VectorXd>) {}
};

// expect: a particle model needs `static std::optional<std::string> failure([const Params&,] const World&, const State&, double time)`
struct FailureReturningBool : Valid {
  static bool failure(const World&, const State&, double) { return false; }
};

// expect: a controller needs `double period() const`: its control period in seconds
struct ControllerWithoutPeriod {
  explicit ControllerWithoutPeriod(const Valid::Params&) {}
  void control(const SensorReadings&, Eigen::Ref<Eigen::VectorXd>) {}
};

constexpr auto no_uncertainty = distributions();

}  // namespace

template class partrace::Particle<MetricsWithoutTime, decltype(no_uncertainty), PassiveController>;
template class partrace::Particle<NonStaticFailureClass, decltype(no_uncertainty), PassiveController>;
template class partrace::Particle<ApplyCommandWithoutWorld, decltype(no_uncertainty), PassiveController>;
template class partrace::Particle<FailureReturningBool, decltype(no_uncertainty), PassiveController>;
template class partrace::Particle<Valid, decltype(no_uncertainty), ControllerWithoutPeriod>;

// The search layer on problems with known answers: the standard-normal maps against closed forms,
// subset simulation and cross-entropy importance sampling against exact tail probabilities
// (interval coverage over 30 seeds), boundary search against a plane and a circle, the curb's
// switching step height against plain runs either side of it, and bit-reproducibility over thread
// counts.
#include <partrace/io/search_journal.hpp>
#include <partrace/multibody/model_builder.hpp>
#include <partrace/particle/ensemble.hpp>
#include <partrace/robots/quadruped/quadruped.hpp>
#include <partrace/sampling/distribution_set.hpp>
#include <partrace/search/boundary_search.hpp>
#include <partrace/search/cross_entropy.hpp>
#include <partrace/search/design_boundaries.hpp>
#include <partrace/search/particle_boundaries.hpp>
#include <partrace/search/standard_normal_space.hpp>
#include <partrace/search/stopping_rule.hpp>
#include <partrace/search/subset_simulation.hpp>

#include <doctest/doctest.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <optional>
#include <span>
#include <vector>

namespace test_search {

using namespace partrace;
using namespace partrace::search;

namespace {

// P(Z > 3.5) in one dimension.
const double gaussian_tail_truth = 0.5 * std::erfc(3.5 / std::numbers::sqrt2);
auto gaussian_tail() {
  return function_limit_state(1, [](std::span<const double> z) { return 3.5 - z[0]; });
}

// A linear limit state in 15 dimensions: beta - sum z / sqrt(15), P = Phi(-beta) = 1e-5.
constexpr std::size_t linear_dimensions = 15;
constexpr double linear_truth = 1e-5;
auto linear_15() {
  const double beta = -normal_quantile(linear_truth);
  return function_limit_state(linear_dimensions, [beta](std::span<const double> z) {
    double sum = 0.0;
    for (double value : z) sum += value;
    return beta - sum / std::sqrt(static_cast<double>(linear_dimensions));
  });
}

// A parabolic limit state in 2 dimensions: fails when z1 > 3 + z2^2 / 2. Its probability,
// the integral of phi(z2) Phi(-(3 + z2^2 / 2)) over z2, by the trapezoid rule as the oracle.
auto parabola() {
  return function_limit_state(2, [](std::span<const double> z) { return 3.0 + 0.5 * z[1] * z[1] - z[0]; });
}
double parabola_truth() {
  const double step = 1e-3;
  double sum = 0.0;
  for (double z2 = -12.0; z2 <= 12.0; z2 += step) sum += normal_density(z2) * normal_cdf(-(3.0 + 0.5 * z2 * z2));
  return sum * step;
}

// How many of `seeds` runs of `estimator(seed)` have a 95 % interval covering `truth`.
template <class Estimator>
int covering_runs(int seeds, double truth, Estimator estimator) {
  int covering = 0;
  for (int seed = 1; seed <= seeds; ++seed) {
    const FailureProbability result = estimator(static_cast<std::uint64_t>(seed));
    covering += result.ci95.low <= truth && truth <= result.ci95.high;
  }
  return covering;
}

}  // namespace

TEST_CASE("search: normal quantile inverts the normal cdf to 1e-13 relative in both tails") {
  for (double z : {-8.0, -5.0, -3.5, -1.0, -0.1, 0.0, 0.3, 2.0, 4.0}) {
    const double p = normal_cdf(z);
    CHECK(normal_quantile(p) == doctest::Approx(z).epsilon(1e-12));
  }
  CHECK(normal_quantile(0.975) == doctest::Approx(1.959963984540054).epsilon(1e-14));
  CHECK_THROWS_AS(normal_quantile(1.5), std::invalid_argument);
}

TEST_CASE("search: the standard-normal space maps z to each distribution's quantile at Phi(z)") {
  struct Params {
    double a = 2.0;
    double b = 0.0;
    double c = 0.0;
    double d = 0.0;
  };
  const auto set = distributions(field<&Params::a>("a", normal_relative(0.1)), field<&Params::b>("b", uniform(-1.0, 3.0)),
                                 field<&Params::c>("c", truncated_normal(1.0, 0.5, 2.0)), field<&Params::d>("d", log_normal(0.0, 0.5)));
  const StandardNormalSpace space(set, Params{});
  CHECK(space.dimensions() == 4);
  const std::vector<double> median{0.0, 0.0, 0.0, 0.0};
  const Params at_median = space.params(median);
  CHECK(at_median.a == doctest::Approx(2.0));
  CHECK(at_median.b == doctest::Approx(1.0));
  CHECK(at_median.c == doctest::Approx(1.0));
  CHECK(at_median.d == doctest::Approx(1.0));
  // z = 1: N(2, 0.2) cut at 3 sigma has its quantile at Phi(-3) + Phi(1) (1 - 2 Phi(-3)).
  const std::vector<double> one{1.0, 1.0, 1.0, 1.0};
  const Params at_one = space.params(one);
  const double cut_3 = normal_cdf(-3.0);
  CHECK(at_one.a == doctest::Approx(2.0 + 0.2 * normal_quantile(cut_3 + normal_cdf(1.0) * (1.0 - 2.0 * cut_3))).epsilon(1e-12));
  CHECK(at_one.b == doctest::Approx(-1.0 + 4.0 * normal_cdf(1.0)));
  CHECK(at_one.d == doctest::Approx(std::exp(0.5)));
  // Far tails stay inside the cut.
  const std::vector<double> far{40.0, -40.0, -40.0, 0.0};
  const Params at_far = space.params(far);
  CHECK(at_far.a <= 2.0 + 3.0 * 0.2);
  CHECK(at_far.a == doctest::Approx(2.6));
  CHECK(at_far.c == doctest::Approx(0.0));
  CHECK_THROWS_AS(space.params(std::vector<double>{0.0}), std::invalid_argument);
}

TEST_CASE("search: subset simulation's 95 % intervals cover P(Z > 3.5), a 15-d linear 1e-5 and a parabola in >= 90 % of 30 seeds") {
  SubsetSimulationOptions options;
  options.samples_per_level = 1000;
  auto run = [&](const auto& limit_state) {
    return [&, limit_state](std::uint64_t seed) {
      SubsetSimulationOptions seeded = options;
      seeded.seed = seed;
      return subset_simulation(limit_state, seeded);
    };
  };
  CHECK(covering_runs(30, gaussian_tail_truth, run(gaussian_tail())) >= 27);
  CHECK(covering_runs(30, linear_truth, run(linear_15())) >= 27);
  CHECK(covering_runs(30, parabola_truth(), run(parabola())) >= 27);
  const FailureProbability linear = subset_simulation(linear_15(), options);
  // Levels 1e-1 .. 1e-4 (and 1e-5 when the last conditional level holds fewer than p0 N failures).
  CHECK(linear.thresholds.size() >= 4);
  CHECK(linear.thresholds.size() <= 5);
  CHECK(linear.simulations <= 1000 + linear.thresholds.size() * 900);  // unmoved candidates cost nothing
  CHECK(linear.cv < 0.6);
  CHECK(!linear.failing.empty());
  for (const Sample& sample : linear.failing) CHECK(sample.margin < 0.0);
}

TEST_CASE("search: cross-entropy importance sampling's 95 % intervals cover the same three truths in >= 90 % of 30 seeds") {
  CrossEntropyOptions options;
  auto run = [&](const auto& limit_state) {
    return [&, limit_state](std::uint64_t seed) {
      CrossEntropyOptions seeded = options;
      seeded.seed = seed;
      return cross_entropy(limit_state, seeded);
    };
  };
  CHECK(covering_runs(30, gaussian_tail_truth, run(gaussian_tail())) >= 27);
  CHECK(covering_runs(30, linear_truth, run(linear_15())) >= 27);
  CHECK(covering_runs(30, parabola_truth(), run(parabola())) >= 27);
  const FailureProbability linear = cross_entropy(linear_15(), options);
  CHECK(linear.estimate == doctest::Approx(linear_truth).epsilon(0.2));
  CHECK(linear.cv < 0.1);
}

TEST_CASE("search: Clopper-Pearson's upper 95 % end solves P(Binomial(n, u) <= k) = 0.025, 1 - 0.025^(1/n) for k = 0") {
  CHECK(search::detail::clopper_pearson_upper(0, 100) == doctest::Approx(1.0 - std::pow(0.025, 0.01)).epsilon(1e-14));
  // 1 of 10: (1 - u)^10 + 10 u (1 - u)^9 = 0.025 at u = 0.4450 (the tabulated exact interval is 0.0025-0.4450).
  const double u = search::detail::clopper_pearson_upper(1, 10);
  CHECK(std::pow(1.0 - u, 10) + 10.0 * u * std::pow(1.0 - u, 9) == doctest::Approx(0.025).epsilon(1e-10));
  CHECK(u == doctest::Approx(0.4450).epsilon(1e-3));
  CHECK(search::detail::clopper_pearson_upper(10, 10) == 1.0);
  CHECK_THROWS_AS(search::detail::clopper_pearson_upper(3, 2), std::invalid_argument);
}

TEST_CASE("search: with no failure found, P(Z > 8) = 6e-16 gets a finite 95 % upper bound p0^L (1 - 0.025^(1/N)) that covers it") {
  const double truth = 0.5 * std::erfc(8.0 / std::numbers::sqrt2);
  const auto far_tail = function_limit_state(1, [](std::span<const double> z) { return 8.0 - z[0]; });
  constexpr std::size_t samples = 100;
  const double zero_of_n = 1.0 - std::pow(0.025, 1.0 / static_cast<double>(samples));
  SubsetSimulationOptions subset;
  subset.samples_per_level = samples;
  subset.max_levels = 3;  // levels 0.1 and 0.01, then 100 chain samples above z = 2.3: none beyond 8
  CrossEntropyOptions entropy;
  entropy.samples_per_level = samples;
  entropy.final_samples = samples;
  entropy.max_levels = 1;  // the mean moves to about 1.75 once: no final sample beyond 8
  int covered = 0;
  for (std::uint64_t seed = 1; seed <= 30; ++seed) {
    subset.seed = seed;
    const FailureProbability levels = subset_simulation(far_tail, subset);
    REQUIRE(levels.estimate == 0.0);
    REQUIRE(levels.thresholds.size() == 2);
    CHECK(levels.ci95.low == 0.0);
    CHECK(levels.ci95.high == doctest::Approx(0.1 * 0.1 * zero_of_n).epsilon(1e-12));
    entropy.seed = seed;
    const FailureProbability shifted = cross_entropy(far_tail, entropy);
    REQUIRE(shifted.estimate == 0.0);
    CHECK(shifted.ci95.high == doctest::Approx(zero_of_n).epsilon(1e-12));
    covered += std::isfinite(levels.ci95.high) && truth <= levels.ci95.high && std::isfinite(shifted.ci95.high) && truth <= shifted.ci95.high;
  }
  CHECK(covered == 30);
  // Plain Monte Carlo, a single level: 0 of N bounds P by 1 - 0.025^(1/N).
  subset.max_levels = 1;
  const FailureProbability plain = subset_simulation(far_tail, subset);
  CHECK(plain.simulations == samples);
  CHECK(plain.ci95.high == doctest::Approx(zero_of_n).epsilon(1e-12));
}

TEST_CASE("search: estimates are bit-identical on 1 and 2 threads") {
  SubsetSimulationOptions subset;
  CrossEntropyOptions entropy;
  const FailureProbability subset_1 = subset_simulation(linear_15(), subset);
  subset.threads = 2;
  const FailureProbability subset_2 = subset_simulation(linear_15(), subset);
  CHECK(subset_1.estimate == subset_2.estimate);
  CHECK(subset_1.cv == subset_2.cv);
  CHECK(subset_1.simulations == subset_2.simulations);
  REQUIRE(subset_1.failing.size() == subset_2.failing.size());
  for (std::size_t k = 0; k < subset_1.failing.size(); ++k) CHECK(subset_1.failing[k].z == subset_2.failing[k].z);
  const FailureProbability entropy_1 = cross_entropy(linear_15(), entropy);
  entropy.threads = 2;
  const FailureProbability entropy_2 = cross_entropy(linear_15(), entropy);
  CHECK(entropy_1.estimate == entropy_2.estimate);
  CHECK(entropy_1.simulations == entropy_2.simulations);
}

TEST_CASE("search: bad estimator options throw naming the field") {
  SubsetSimulationOptions subset;
  subset.level_probability = 0.3;
  CHECK_THROWS_WITH_AS(subset_simulation(gaussian_tail(), subset), doctest::Contains("samples_per_level * level_probability"), std::invalid_argument);
  CrossEntropyOptions entropy;
  entropy.elite_fraction = 1.5;
  CHECK_THROWS_WITH_AS(cross_entropy(gaussian_tail(), entropy), doctest::Contains("elite_fraction"), std::invalid_argument);
}

namespace {

// Labels by a margin function: "inside" where it is positive.
template <class Margin>
struct SignProblem {
  std::size_t d;
  Margin margin;
  std::size_t dimensions() const { return d; }
  std::string label(std::span<const double> x, std::size_t) const { return margin(x) > 0.0 ? "inside" : "outside"; }
};
template <class Margin>
SignProblem<Margin> sign_problem(std::size_t d, Margin margin) {
  return {d, margin};
}

// A lattice of labelled points over [-3, 3]^d (scaled coordinates times `scales`).
template <class Problem>
std::vector<LabelledPoint> lattice(const Problem& problem, const std::vector<double>& scales) {
  std::vector<LabelledPoint> points;
  const std::size_t d = scales.size();
  std::vector<int> counter(d, 0);
  for (std::size_t n = 0;; ++n) {
    std::vector<double> x(d);
    for (std::size_t i = 0; i < d; ++i) x[i] = (-3.0 + 1.5 * counter[i]) * scales[i];
    points.push_back({x, problem.label(x, 0), n});
    std::size_t i = 0;
    while (i < d && ++counter[i] == 5) counter[i++] = 0;
    if (i == d) break;
  }
  return points;
}

}  // namespace

TEST_CASE("search: boundary search finds a plane in 3 scaled dimensions to tolerance, with its normal") {
  // 2 x0 / 0.5 - x1 / 2 + x2 / 10 = 1 in raw coordinates: the plane n . y = 1 / |(2, -1, 1)| in scaled ones.
  const std::vector<double> scales{0.5, 2.0, 10.0};
  const std::vector<double> unit_normal{2.0 / std::sqrt(6.0), -1.0 / std::sqrt(6.0), 1.0 / std::sqrt(6.0)};
  const auto problem = sign_problem(3, [&](std::span<const double> x) { return 1.0 - (2.0 * x[0] / 0.5 - x[1] / 2.0 + x[2] / 10.0); });
  BoundaryOptions options;
  options.tolerance = 1e-3;
  const std::vector<BoundaryPoint> boundaries = find_boundaries(problem, lattice(problem, scales), scales, options);
  REQUIRE(boundaries.size() == options.max_pairs);
  for (const BoundaryPoint& boundary : boundaries) {
    const double level = 2.0 * boundary.point[0] / 0.5 - boundary.point[1] / 2.0 + boundary.point[2] / 10.0;
    CHECK(std::abs(level - 1.0) / std::sqrt(6.0) <= options.tolerance);  // distance to the plane, scaled units
    REQUIRE(boundary.normal.size() == 3);
    // From inside toward outside: along +n when inside is where n . y < 1.
    const double sign = boundary.inside_label == "inside" ? 1.0 : -1.0;
    for (std::size_t i = 0; i < 3; ++i) CHECK(boundary.normal[i] == doctest::Approx(sign * unit_normal[i]).epsilon(1e-6));
  }
}

TEST_CASE("search: boundary search finds a circle of radius 2 to tolerance, with radial normals to 1e-3") {
  const std::vector<double> scales{1.0, 1.0};
  const auto problem = sign_problem(2, [](std::span<const double> x) { return 2.0 - std::hypot(x[0], x[1]); });
  BoundaryOptions options;
  options.tolerance = 1e-4;
  options.normal_step = 0.05;
  options.max_pairs = 5;  // the lattice has 5 points inside the circle
  options.threads = 2;
  const std::vector<BoundaryPoint> boundaries = find_boundaries(problem, lattice(problem, scales), scales, options);
  REQUIRE(boundaries.size() == options.max_pairs);
  for (const BoundaryPoint& boundary : boundaries) {
    const double radius = std::hypot(boundary.point[0], boundary.point[1]);
    CHECK(std::abs(radius - 2.0) <= options.tolerance);
    const double sign = boundary.inside_label == "inside" ? 1.0 : -1.0;
    CHECK(boundary.normal[0] == doctest::Approx(sign * boundary.point[0] / radius).epsilon(1e-3));
    CHECK(boundary.normal[1] == doctest::Approx(sign * boundary.point[1] / radius).epsilon(1e-3));
  }
  options.threads = 1;
  const std::vector<BoundaryPoint> serial = find_boundaries(problem, lattice(problem, scales), scales, options);
  REQUIRE(serial.size() == boundaries.size());
  for (std::size_t k = 0; k < serial.size(); ++k) CHECK(serial[k].point == boundaries[k].point);
}

TEST_CASE("search: boundaries_between bisects the given pairs of a circle, result k for pair k, nothing for a same-label pair") {
  const std::vector<double> scales{1.0, 1.0};
  const auto problem = sign_problem(2, [](std::span<const double> x) { return 2.0 - std::hypot(x[0], x[1]); });
  const std::vector<LabelledPoint> points{{{0.0, 0.0}, "inside", 0}, {{3.0, 0.0}, "outside", 1}, {{0.0, -3.0}, "outside", 2}, {{1.0, 0.0}, "inside", 3}};
  BoundaryOptions options;
  options.tolerance = 1e-4;
  options.normal_step = 0.05;
  const std::vector<std::optional<BoundaryPoint>> found = boundaries_between(problem, points, {{0, 1}, {3, 0}, {0, 2}}, scales, options);
  REQUIRE(found.size() == 3);
  REQUIRE(found[0]);
  CHECK(found[0]->point[0] == doctest::Approx(2.0).epsilon(1e-4));
  CHECK(found[0]->normal[0] == doctest::Approx(1.0).epsilon(1e-3));  // inside toward outside: radial
  CHECK(!found[1]);                                                   // both inside: nothing to bisect
  REQUIRE(found[2]);
  CHECK(found[2]->point[1] == doctest::Approx(-2.0).epsilon(1e-4));
  CHECK(found[2]->normal[1] == doctest::Approx(-1.0).epsilon(1e-3));
  CHECK_THROWS_WITH_AS(boundaries_between(problem, points, {{0, 4}}, scales, options), doctest::Contains("out of range"), std::invalid_argument);
}

namespace {

// A block coasting on a frictionless rail (no force along it) for 1 s from an uncertain launch
// speed v0 ~ N(1, 0.2^2) m/s: it ends at v0 metres, and fails once it passes `rail_end`, so
// P(failure) = Phi(-(rail_end - 1) / 0.2) exactly, whatever the time step.
struct Coaster {
  struct Params {
    double mass = 1.0;          ///< kg (irrelevant without force)
    double launch_speed = 1.0;  ///< m/s
  };
  static inline double rail_end = 1.7;  ///< m
  static World build_world(const Params& params) {
    ModelBuilder builder;
    builder.add_body("block", "world", JointSpec::prismatic("rail", Vector3::UnitX()), point_mass(params.mass, Vector3::Zero()));
    Model model = builder.build();
    geometry::CollisionModel collision(model);
    return World(std::move(model), std::move(collision));
  }
  static State initial_state(const Params& params, const World& world) {
    State state = State::neutral(world.model());
    state.v(0) = params.launch_speed;
    return state;
  }
  static std::vector<std::string> channel_names() { return {"position"}; }
  static void record(const World&, const State& x, double, std::span<double> channels) { channels[0] = x.q(0); }
  static std::optional<std::string> failure(const World&, const State& x, double) {
    if (x.q(0) > rail_end) return "passed the end of the rail";
    return std::nullopt;
  }
  static double margin(const Params&, const Trace& trace) {
    double farthest = trace.final_state[0];
    for (std::size_t i = 0; i < trace.telemetry.sample_count(); ++i) farthest = std::max(farthest, trace.telemetry.at(i, 0));
    return rail_end - farthest;
  }
};

constexpr auto coaster_uncertainty = distributions(field<&Coaster::Params::mass>("mass", normal_relative(0.1)),
                                                   field<&Coaster::Params::launch_speed>("launch_speed", normal(1.0, 0.2)));
using CoasterParticle = Particle<Coaster, decltype(coaster_uncertainty), PassiveController>;

CoasterParticle coaster() {
  ParticleOptions options;
  options.duration = 1.0;
  options.time_step = 0.01;
  options.telemetry_period = 0.1;
  return CoasterParticle(coaster_uncertainty, {}, options);
}

}  // namespace

TEST_CASE("search: subset simulation on a particle brackets its exact failure probability, replays its failures, and is thread-independent") {
  Coaster::rail_end = 1.7;
  const double truth = normal_cdf(-(1.7 - 1.0) / 0.2);  // 2.3e-4
  const CoasterParticle particle = coaster();
  const ParticleLimitState<CoasterParticle> limit_state(particle, 11);
  SubsetSimulationOptions options;
  options.samples_per_level = 200;
  const FailureProbability serial = subset_simulation(limit_state, options);
  CHECK(serial.ci95.low <= truth);
  CHECK(truth <= serial.ci95.high);
  CHECK(serial.numerical_failures == 0);
  REQUIRE(!serial.failing.empty());
  for (const Sample& sample : serial.failing) {
    const Trace replay = particle.run(limit_state.params(sample.z), limit_state.seed(), sample.index);
    CHECK(replay.outcome == Outcome::failure);
    CHECK(trace_margin<Coaster>(limit_state.params(sample.z), replay) == sample.margin);
  }
  options.threads = 2;
  const FailureProbability parallel = subset_simulation(limit_state, options);
  CHECK(parallel.estimate == serial.estimate);
  CHECK(parallel.simulations == serial.simulations);
}

TEST_CASE("search: boundary search between particles finds the launch speed that reaches the rail's end, normal along the speed") {
  Coaster::rail_end = 1.2;
  const CoasterParticle particle = coaster();
  const std::vector<Trace> traces = Ensemble<CoasterParticle>(particle, 60, 5).run();
  BoundaryOptions options;
  options.max_pairs = 3;
  options.tolerance = 1e-3;
  const std::vector<BoundaryPoint> boundaries = particle_boundaries(particle, 5, traces, options);
  REQUIRE(boundaries.size() == 3);
  for (const BoundaryPoint& boundary : boundaries) {
    CHECK(boundary.point[1] == doctest::Approx(1.2).epsilon(0.2 * 1e-3 * 2));  // tolerance 1e-3 standard deviations of ~0.2 m/s
    const double sign = boundary.inside_label == "success" ? 1.0 : -1.0;
    // The offsets of the nearby boundary points are known to the tolerance, over a baseline of 2 h.
    const double slope_error = options.tolerance / options.normal_step;
    CHECK(std::abs(boundary.normal[0]) <= slope_error);
    CHECK(boundary.normal[1] == doctest::Approx(sign).epsilon(slope_error * slope_error));
    CHECK(boundary.differing_events.empty());
  }
}

namespace {

// The curb experiment's particle (examples/quadruped_curb.cpp) with step height `step_height` (m),
// traced for the crossing step only (0.8 s).
robots::quadruped::LinksInitialStateParticle curb_particle(double step_height) {
  ParticleOptions options;
  options.duration = 0.8;
  options.time_step = 5e-4;
  options.control_lag = {0.002, 0.0005};
  robots::quadruped::Params nominal;
  nominal.task = robots::quadruped::curb_crossing_task(step_height);
  return {robots::quadruped::links_initial_state_uncertainty, nominal, options};
}

void set_step_height(robots::quadruped::Params& params, std::span<const double> design) { params.task.step_height = design[0]; }

}  // namespace

TEST_CASE("search: design boundary finds each curb start's step height where striking turns into clearing, as plain runs either side show") {
  const std::uint64_t seed = 7;
  const auto particle = curb_particle(0.03);
  std::vector<Trace> starts(3);
  for (std::size_t k = 0; k < starts.size(); ++k) starts[k].index = k + 1;
  BoundaryOptions options;
  options.tolerance = 0.02;  // of the 0.02 m segment
  options.threads = 2;
  const DesignSegment segment{{0.02}, {0.04}};
  const DesignBoundaries found = design_boundaries(particle, seed, starts, segment, set_step_height, touch_label("obstacle"), options);
  REQUIRE(found.points.size() == starts.size());
  CHECK(found.same_at_both_ends.empty());
  for (const BoundaryPoint& point : found.points) {
    CHECK(point.inside_label == "touches obstacle");
    CHECK(point.outside_label == "never touches obstacle");
    CHECK(std::abs(point.outside[0] - point.inside[0]) <= options.tolerance * 0.02 + 1e-15);
    CHECK(point.point[0] > 0.02);
    CHECK(point.point[0] < 0.04);
    CHECK(point.differing_events == std::vector<std::string>{"obstacle/RF disappears"});
    // The oracle: the plain Monte Carlo particle of each bracket end's step height, which samples
    // the same start itself, strikes at the lower end and clears at the upper.
    CHECK(touch_label("obstacle")(curb_particle(point.inside[0]).run(seed, point.index)) == "touches obstacle");
    CHECK(touch_label("obstacle")(curb_particle(point.outside[0]).run(seed, point.index)) == "never touches obstacle");
  }
  CHECK_THROWS_WITH_AS(design_boundaries(particle, seed, starts, {{0.02}, {0.02}}, set_step_height, touch_label("obstacle"), options),
                       doctest::Contains("same point"), std::invalid_argument);
}

namespace {

// A limit state that raises `cancel` once it has computed `trip` margins, as Ctrl-C would.
template <class L>
struct TrippingLimitState {
  const L& inner;
  std::atomic<std::size_t>& computed;
  std::atomic<bool>& cancel;
  std::size_t trip;
  std::size_t dimensions() const { return inner.dimensions(); }
  double margin(std::span<const double> z, std::size_t index) const {
    if (++computed >= trip) cancel.store(true);
    return inner.margin(z, index);
  }
};

}  // namespace

TEST_CASE("search: a subset simulation interrupted mid-level resumes from its journal to the same bits, simulating only the rest") {
  Coaster::rail_end = 1.7;
  const CoasterParticle particle = coaster();
  const ParticleLimitState<CoasterParticle> limit_state(particle, 11);
  SubsetSimulationOptions options;
  options.samples_per_level = 200;
  options.threads = 2;
  const FailureProbability uninterrupted = subset_simulation(limit_state, options);
  const std::filesystem::path path = std::filesystem::temp_directory_path() / "partrace_test_search_journal.tsv";
  std::atomic<std::size_t> computed{0};
  std::atomic<bool> cancel{false};
  const TrippingLimitState<ParticleLimitState<CoasterParticle>> tripping{limit_state, computed, cancel, 300};  // within the second level
  {
    io::SearchJournal journal(path, false);
    CHECK_THROWS_AS(subset_simulation(io::JournaledLimitState(tripping, journal, &cancel), options), io::SearchInterrupted);
    CHECK(journal.size() >= 300);
    CHECK(journal.size() < uninterrupted.simulations);
  }
  const std::size_t before_resume = computed.load();
  cancel.store(false);
  io::SearchJournal journal(path, true);
  const std::size_t kept = journal.size();
  const TrippingLimitState<ParticleLimitState<CoasterParticle>> counting{limit_state, computed, cancel, std::size_t(-1)};
  const FailureProbability resumed = subset_simulation(io::JournaledLimitState(counting, journal, &cancel), options);
  CHECK(resumed.estimate == uninterrupted.estimate);
  CHECK(resumed.cv == uninterrupted.cv);
  CHECK(resumed.ci95.low == uninterrupted.ci95.low);
  CHECK(resumed.simulations == uninterrupted.simulations);
  REQUIRE(resumed.failing.size() == uninterrupted.failing.size());
  for (std::size_t k = 0; k < resumed.failing.size(); ++k) {
    CHECK(resumed.failing[k].index == uninterrupted.failing[k].index);
    CHECK(resumed.failing[k].z == uninterrupted.failing[k].z);
  }
  CHECK(computed.load() - before_resume == uninterrupted.simulations - kept);
  std::filesystem::remove(path);
}

TEST_CASE("search: --until-ci grows each group in batches until its interval is narrow, the same on 2 threads and when resumed") {
  Coaster::rail_end = 1.2;  // P(failure) = Phi(-1) = 0.16
  Ensemble<CoasterParticle> ensemble(3);
  ensemble.add_group("short_batches", 20, coaster());
  ensemble.add_group("long_batches", 50, coaster());
  const StoppingRule rule{0.15, 400};
  const std::vector<Trace> serial = run_until_interval(ensemble, rule, {});
  std::size_t counts[2] = {0, 0};
  std::size_t successes[2] = {0, 0};
  for (const Trace& trace : serial) {
    CHECK(trace.index % 2 == static_cast<std::size_t>(trace.group));
    ++counts[trace.group];
    successes[trace.group] += trace.outcome == Outcome::success;
  }
  for (int g = 0; g < 2; ++g) {
    CHECK(counts[g] % ensemble.groups()[g].particles == 0);
    CHECK(success_interval_width(successes[g], counts[g] - successes[g]) < rule.interval_width);
    // One batch fewer would not have been narrow enough: the rule stopped at the first round it could.
    std::size_t earlier_successes = 0;
    const std::size_t earlier = counts[g] - ensemble.groups()[g].particles;
    for (const Trace& trace : serial) earlier_successes += trace.group == g && trace.index / 2 < earlier && trace.outcome == Outcome::success;
    CHECK(success_interval_width(earlier_successes, earlier - earlier_successes) >= rule.interval_width);
  }
  Execution parallel;
  parallel.threads = 2;
  const std::vector<Trace> threaded = run_until_interval(ensemble, rule, parallel);
  REQUIRE(threaded.size() == serial.size());
  for (std::size_t k = 0; k < serial.size(); ++k) {
    CHECK(threaded[k].index == serial[k].index);
    CHECK(threaded[k].final_state == serial[k].final_state);
  }
  // A resumed run is given the finished traces, runs only the rest, and ends on the same set.
  const std::vector<Trace> finished(serial.begin(), serial.begin() + static_cast<std::ptrdiff_t>(serial.size() / 2));
  const std::vector<Trace> rest = run_until_interval(ensemble, rule, {}, finished);
  CHECK(finished.size() + rest.size() == serial.size());
  CHECK_THROWS_WITH_AS(run_until_interval(ensemble, StoppingRule{1.5, 0}, {}), doctest::Contains("1.5"), std::invalid_argument);
  // Each round split over two "ranks" by index parity (as over MPI), merged before the next is planned: the same traces.
  std::size_t rounds = 0;
  const std::vector<Trace> split = search::detail::grow_until_interval(ensemble, rule, {}, [&](const std::vector<std::size_t>& indices) {
    ++rounds;
    RoundTraces merged;
    for (std::size_t rank = 0; rank < 2; ++rank) {
      std::vector<std::size_t> own;
      for (std::size_t index : indices) {
        if (index % 2 == rank) own.push_back(index);
      }
      for (Trace& trace : search::detail::run_round(ensemble, own, {}).traces) merged.traces.push_back(std::move(trace));
    }
    return merged;
  });
  CHECK(rounds >= 2);
  REQUIRE(split.size() == serial.size());
  for (std::size_t k = 0; k < serial.size(); ++k) {
    CHECK(split[k].index == serial[k].index);
    CHECK(split[k].final_state == serial[k].final_state);
  }
}

}  // namespace test_search

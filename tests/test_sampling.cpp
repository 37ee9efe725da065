// The sampling layer (sampling.hpp): random streams, distributions, their binding to Params fields,
// and the grid, Halton and Latin-hypercube designs. Statistical checks draw 1e5 values and compare
// moments with closed forms within 5 standard errors (a false alarm about once in 1.7 million);
// every stream key is fixed, so a run that passes always passes.

#include <partrace/sampling.hpp>

#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <numbers>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace test_sampling {

using namespace partrace;

namespace {

constexpr int draws = 100'000;

/// Sample moments with the standard errors of the mean and of the standard deviation, the latter
/// from the sample's fourth central moment (valid for any distribution with one).
struct Moments {
  double mean, sd, mean_error, sd_error;
};

Moments moments(const std::vector<double>& values) {
  const double n = static_cast<double>(values.size());
  Moments m{};
  for (const double v : values) m.mean += v / n;
  double second = 0.0;
  double fourth = 0.0;
  for (const double v : values) {
    const double d = v - m.mean;
    second += d * d / n;
    fourth += d * d * d * d / n;
  }
  m.sd = std::sqrt(second);
  m.mean_error = m.sd / std::sqrt(n);
  m.sd_error = std::sqrt(std::max(fourth - second * second, 0.0) / n) / (2.0 * m.sd);
  return m;
}

/// Checks that the sample's mean and standard deviation match `mean` and `sd` within 5 errors.
void check_moments(const std::vector<double>& values, double mean, double sd) {
  const Moments m = moments(values);
  CHECK(std::abs(m.mean - mean) < 5.0 * m.mean_error);
  CHECK(std::abs(m.sd - sd) < 5.0 * m.sd_error);
}

/// `count` draws of `distribution.sample(stream, nominal)` from one stream.
template <class D>
std::vector<double> draw_many(const D& distribution, double nominal, std::uint64_t stream_index, int count = draws) {
  RandomStream stream(2024, stream_index, StreamId::user);
  std::vector<double> values(static_cast<std::size_t>(count));
  for (double& v : values) v = distribution.sample(stream, nominal);
  return values;
}

double standard_normal_pdf(double z) { return std::exp(-0.5 * z * z) / std::sqrt(2.0 * std::numbers::pi); }
double standard_normal_cdf(double z) { return 0.5 * std::erfc(-z / std::numbers::sqrt2); }

/// Standard deviation of N(0, sigma^2) conditioned on |z| <= k sigma:
/// sigma^2 (1 - 2 k phi(k) / (2 Phi(k) - 1)).
double truncated_sd(double sigma, double k) {
  return sigma * std::sqrt(1.0 - 2.0 * k * standard_normal_pdf(k) / (2.0 * standard_normal_cdf(k) - 1.0));
}

/// The message `function` throws as std::invalid_argument ("" if it does not throw).
template <class F>
std::string invalid_argument_message(F function) {
  try {
    function();
  } catch (const std::invalid_argument& error) {
    return error.what();
  }
  return "";
}

/// |actual - expected| <= tolerance |expected|: a purely relative comparison.
bool relatively_close(double actual, double expected, double tolerance) {
  return std::abs(actual - expected) <= tolerance * std::abs(expected);
}

double angle_between(const Vector3& a, const Vector3& b) { return std::atan2(a.cross(b).norm(), a.dot(b)); }

struct TestParams {
  double length = 1.0;                                             // m
  double mass = 2.0;                                               // kg, never bound
  std::array<double, 4> links{0.1, 0.2, 0.3, 0.4};                 // m
  Vector3 axis = Vector3::UnitY();                                 // unit
  std::array<Vector3, 2> axes{Vector3::UnitX(), Vector3::UnitZ()};  // unit
  std::array<double, 3> offsets{0.0, 0.0, 0.0};                    // rad
  Vector3 position = Vector3(0.1, 0.2, 0.3);                       // m
  double radius = 0.05;                                            // m
};

constexpr auto test_set = distributions(
    field<&TestParams::length>("length", normal_relative(0.05)),
    field<&TestParams::links>("links", offset_normal(0.0025)),
    field<&TestParams::axis>("axis", conical_axis_error(0.01)),
    field<&TestParams::axes>("axes", std::array{conical_axis_error(0.01), conical_axis_error(0.02)}),
    field<&TestParams::offsets>("offsets", std::array{normal(0.0, 1.0), normal(5.0, 1.0), normal(10.0, 1.0)}),
    field<&TestParams::position>("position", offset_uniform(0.01)),
    PARTRACE_FIELD(TestParams, radius, uniform(0.04, 0.06)));

using TestSet = std::remove_const_t<decltype(test_set)>;

bool same_bits(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }

/// Whether two Params are the same bits in every bound field and in the unbound mass.
bool same_bits(const TestParams& a, const TestParams& b) {
  const std::vector<NamedValue> x = test_set.values(a);
  const std::vector<NamedValue> y = test_set.values(b);
  const auto same_value = [](const NamedValue& u, const NamedValue& v) { return same_bits(u.value, v.value); };
  return same_bits(a.mass, b.mass) && std::equal(x.begin(), x.end(), y.begin(), same_value);
}

}  // namespace

// Random streams

TEST_CASE("the Philox block function matches the published Random123 known answers") {
  using sampling::detail::philox4x32_10;
  using Block = sampling::detail::PhiloxBlock;
  CHECK(philox4x32_10({0, 0, 0, 0}, {0, 0}) == Block{0x6627e8d5, 0xe169c58d, 0xbc57ac4c, 0x9b00dbd8});
  CHECK(philox4x32_10({0xffffffff, 0xffffffff, 0xffffffff, 0xffffffff}, {0xffffffff, 0xffffffff}) ==
        Block{0x408f276d, 0x41c83b0e, 0xa20bc7c6, 0x6d5451fd});
  CHECK(philox4x32_10({0x243f6a88, 0x85a308d3, 0x13198a2e, 0x03707344}, {0xa4093822, 0x299f31d0}) ==
        Block{0xd16cfe09, 0x94fdcceb, 0x5001e420, 0x24126ea1});
}

TEST_CASE("a stream's draws depend only on its key") {
  RandomStream first(7, 3, StreamId::sensor_noise);
  RandomStream second(7, 3, StreamId::sensor_noise);
  for (int i = 0; i < 1000; ++i) REQUIRE(first.bits() == second.bits());
  CHECK(first.words_drawn() == 1000);

  // A copy continues the same sequence on its own.
  RandomStream copy = first;
  const double from_original = first.normal();
  CHECK(same_bits(copy.normal(), from_original));

  // Particle 7's stream gives the same draws whether or not particles 0..6 drew before it.
  RandomStream fresh(11, 7, StreamId::parameters);
  std::vector<double> alone(50);
  for (double& v : alone) v = fresh.normal();
  for (std::uint64_t index = 0; index < 7; ++index) {
    RandomStream earlier(11, index, StreamId::parameters);
    for (int i = 0; i < 1000; ++i) earlier.normal();
  }
  RandomStream after_others(11, 7, StreamId::parameters);
  for (const double v : alone) CHECK(same_bits(after_others.normal(), v));
}

TEST_CASE("different seeds, particles and stream ids give unrelated sequences") {
  const auto words = [](RandomStream stream) {
    std::vector<std::uint64_t> out(200);
    for (auto& w : out) w = stream.bits();
    return out;
  };
  const std::vector<std::vector<std::uint64_t>> sequences{
      words(RandomStream(1, 0, StreamId::parameters)),   words(RandomStream(1, 1, StreamId::parameters)),
      words(RandomStream(1, 0, StreamId::sensor_noise)), words(RandomStream(2, 0, StreamId::parameters)),
      words(RandomStream(1, 0, user_stream(0))),         words(RandomStream(1, 0, user_stream(1)))};
  // Any shared word, at any position, would reveal overlapping or shifted sequences.
  std::set<std::uint64_t> all;
  for (const auto& sequence : sequences) all.insert(sequence.begin(), sequence.end());
  CHECK(all.size() == sequences.size() * 200);
}

TEST_CASE("uniform01 is uniform on the unit interval with no lag-1 correlation") {
  RandomStream stream(5, 0, StreamId::parameters);
  std::vector<double> u(draws);
  for (double& v : u) v = stream.uniform01();
  CHECK(*std::min_element(u.begin(), u.end()) >= 0.0);
  CHECK(*std::max_element(u.begin(), u.end()) < 1.0);
  check_moments(u, 0.5, std::sqrt(1.0 / 12.0));
  // Lag-1 autocorrelation of independent draws is 0 with standard error 1 / sqrt(n).
  double covariance = 0.0;
  for (std::size_t i = 1; i < u.size(); ++i) covariance += (u[i] - 0.5) * (u[i - 1] - 0.5);
  const double correlation = covariance / static_cast<double>(u.size() - 1) * 12.0;
  CHECK(std::abs(correlation) < 5.0 / std::sqrt(static_cast<double>(draws)));
  // Each tenth of [0, 1) holds a tenth of the draws: binomial counts.
  std::array<int, 10> counts{};
  for (const double v : u) ++counts[static_cast<std::size_t>(v * 10.0)];
  for (const int count : counts) CHECK(std::abs(count - draws / 10) < 5.0 * std::sqrt(draws * 0.1 * 0.9));
}

TEST_CASE("normal() follows the standard normal distribution") {
  RandomStream stream(5, 1, StreamId::parameters);
  std::vector<double> z(draws);
  for (double& v : z) v = stream.normal();
  check_moments(z, 0.0, 1.0);
  // The fraction below a few points matches Phi (binomial standard error).
  for (const double x : {-2.0, -1.0, 0.0, 0.5, 1.5}) {
    const double expected = standard_normal_cdf(x);
    const auto below = std::count_if(z.begin(), z.end(), [x](double v) { return v < x; });
    const double fraction = static_cast<double>(below) / draws;
    CHECK(std::abs(fraction - expected) < 5.0 * std::sqrt(expected * (1.0 - expected) / draws));
  }
}

TEST_CASE("uniform_index is unbiased and rejects an empty range") {
  RandomStream stream(5, 2, StreamId::parameters);
  std::array<int, 3> counts{};
  for (int i = 0; i < draws; ++i) ++counts[stream.uniform_index(3)];
  for (const int count : counts) CHECK(std::abs(count - draws / 3.0) < 5.0 * std::sqrt(draws * 2.0 / 9.0));
  CHECK_THROWS_AS(stream.uniform_index(0), std::invalid_argument);
}

// Distributions

TEST_CASE("normal and offset_normal match their mean and sigma") {
  check_moments(draw_many(normal(1.5, 0.2), 99.0, 0), 1.5, 0.2);
  check_moments(draw_many(offset_normal(0.01), 0.3, 1), 0.3, 0.01);
  RandomStream stream(1, 0, StreamId::sensor_noise);
  std::vector<double> noise(draws);
  for (double& v : noise) v = normal(0.0, 0.01).sample(stream);
  check_moments(noise, 0.0, 0.01);
}

TEST_CASE("truncated normals match the closed-form truncated sigma and never leave their bounds") {
  // k = 0.9 exercises the uniform-proposal branch (its sd is 5 % below a uniform's), k = 1.5 and 3
  // the normal-proposal branch.
  for (const double k : {0.9, 1.5, 3.0}) {
    CAPTURE(k);
    const auto distribution = truncated_normal(1.0, 0.5, k);
    const std::vector<double> values = draw_many(distribution, 0.0, static_cast<std::uint64_t>(10 * k));
    check_moments(values, 1.0, truncated_sd(0.5, k));
    CHECK(*std::min_element(values.begin(), values.end()) >= distribution.lower());
    CHECK(*std::max_element(values.begin(), values.end()) <= distribution.upper());
    CHECK(distribution.lower() == 1.0 - 0.5 * k);
  }
}

TEST_CASE("normal_relative is centred on the nominal with sigma a fraction of |nominal|, cut at 3 sigma") {
  for (const double nominal : {2.0, -0.7, 10.0}) {
    CAPTURE(nominal);
    const auto distribution = normal_relative(0.05);
    const std::vector<double> values = draw_many(distribution, nominal, 3);
    check_moments(values, nominal, truncated_sd(0.05 * std::abs(nominal), 3.0));
    CHECK(*std::min_element(values.begin(), values.end()) >= distribution.lower(nominal));
    CHECK(*std::max_element(values.begin(), values.end()) <= distribution.upper(nominal));
  }
  // Without a cut it is the full normal.
  check_moments(draw_many(normal_relative(0.1, std::numeric_limits<double>::infinity()), 4.0, 4), 4.0, 0.4);
}

TEST_CASE("the uniform family stays in range and matches its mean and sigma, and constant is constant") {
  const std::vector<double> absolute = draw_many(uniform(-1.0, 3.0), 50.0, 5);
  check_moments(absolute, 1.0, 4.0 / std::sqrt(12.0));
  CHECK(*std::min_element(absolute.begin(), absolute.end()) >= -1.0);
  CHECK(*std::max_element(absolute.begin(), absolute.end()) <= 3.0);

  const std::vector<double> relative = draw_many(uniform_relative(0.1), 2.0, 6);
  check_moments(relative, 2.0, 0.4 / std::sqrt(12.0));
  CHECK(*std::min_element(relative.begin(), relative.end()) >= 1.8);
  CHECK(*std::max_element(relative.begin(), relative.end()) <= 2.2);

  const std::vector<double> offset = draw_many(offset_uniform(0.01), -0.5, 7);
  check_moments(offset, -0.5, 0.02 / std::sqrt(12.0));
  CHECK(*std::min_element(offset.begin(), offset.end()) >= -0.51);
  CHECK(*std::max_element(offset.begin(), offset.end()) <= -0.49);

  CHECK(uniform(2.0, 4.0).quantile(0.25) == 2.5);
  // constant gives its value whatever the nominal, and draws nothing.
  RandomStream stream(1, 0, StreamId::parameters);
  CHECK(constant(4.2).sample(stream, 7.0) == 4.2);
  CHECK(constant(4.2).sample(stream) == 4.2);
  CHECK(stream.words_drawn() == 0);
  CHECK(uniform_relative(0.5).quantile(1.0, -2.0) == -1.0);
}

TEST_CASE("log_normal's logarithm is normal with mu_log and sigma_log") {
  const std::vector<double> values = draw_many(log_normal(0.5, 0.3), 0.0, 8);
  std::vector<double> logs(values.size());
  std::transform(values.begin(), values.end(), logs.begin(), [](double v) { return std::log(v); });
  check_moments(logs, 0.5, 0.3);
  // The mean of the value itself is exp(mu + sigma^2 / 2).
  const Moments m = moments(values);
  CHECK(std::abs(m.mean - std::exp(0.5 + 0.045)) < 5.0 * m.mean_error);
}

TEST_CASE("conical_axis_error tilts a unit axis by an RMS angle of sigma sqrt(2), uniformly around it") {
  const double sigma = 0.01;
  const Vector3 nominal = Vector3(1.0, 2.0, 3.0).normalized();
  RandomStream stream(3, 0, StreamId::parameters);
  double squared_angles = 0.0;
  Vector3 mean_tilt = Vector3::Zero();
  double largest_norm_error = 0.0;
  for (int i = 0; i < draws; ++i) {
    // The nominal need not be unit length.
    const Vector3 axis = conical_axis_error(sigma).sample(stream, 2.5 * nominal);
    largest_norm_error = std::max(largest_norm_error, std::abs(axis.norm() - 1.0));
    squared_angles += std::pow(angle_between(axis, nominal), 2) / draws;
    mean_tilt += (axis - nominal) / draws;
  }
  CHECK(largest_norm_error < 1e-15);
  // Each squared angle is sigma^2 chi^2_2 (coefficient of variation 1), so the RMS has a relative
  // standard error of 1 / (2 sqrt(n)) = 0.16 %; 1 % leaves room for the atan (0.013 % at sigma = 0.01).
  CHECK(relatively_close(std::sqrt(squared_angles), sigma * std::numbers::sqrt2, 0.01));
  // No preferred tilt direction: the mean offset is far below a single tilt's size.
  CHECK(mean_tilt.norm() < 5.0 * sigma * std::numbers::sqrt2 / std::sqrt(static_cast<double>(draws)));

  // sigma = 0 leaves the (normalised) axis where it was.
  const Vector3 exact = conical_axis_error(0.0).sample(stream, Vector3(0.0, 0.0, -3.0));
  CHECK(exact.isApprox(-Vector3::UnitZ(), 1e-15));
}

TEST_CASE("distributions are literal types usable at compile time") {
  constexpr auto n = normal(0.0, 0.01);
  static_assert(n.sigma() == 0.01);
  constexpr auto cut = truncated_normal(1.0, 0.5, 2.0);
  static_assert(cut.k() == 2.0);
  static_assert(normal_relative(0.05).sigma(-2.0) == 0.1);
  static_assert(Distribution<sampling::Normal, double>);
  static_assert(Distribution<sampling::ConicalAxisError, Vector3>);
  static_assert(!Distribution<sampling::ConicalAxisError, double>);
  static_assert(!Distribution<sampling::Normal, Vector3>);
  static_assert(QuantileDistribution<sampling::Uniform>);
  static_assert(!QuantileDistribution<sampling::Normal>);
  CHECK((cut.upper() == 2.0 && cut.lower() == 0.0));
}

TEST_CASE("invalid distribution and grid parameters throw with the parameter and its value") {
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  constexpr double inf = std::numeric_limits<double>::infinity();
  RandomStream stream(1, 0, StreamId::parameters);
  const std::vector<std::pair<std::function<void()>, std::string>> cases{
      {[] { normal(0.0, -0.1); }, "normal: sigma must be >= 0 and finite, got -0.1"},
      {[] { normal(nan, 1.0); }, "normal: mean must be finite, got nan"},
      {[] { normal(0.0, inf); }, "normal: sigma must be >= 0 and finite, got inf"},
      {[] { truncated_normal(0.0, 1.0, 0.0); }, "truncated_normal: k must be > 0, got 0"},
      {[] { truncated_normal(0.0, 1.0, nan); }, "truncated_normal: k must be > 0, got nan"},
      {[] { normal_relative(-0.05); }, "normal_relative: fraction must be >= 0 and finite, got -0.05"},
      {[] { uniform(1.0, 1.0); }, "uniform: low must be < high, got low = 1, high = 1"},
      {[] { uniform(2.0, 1.0); }, "uniform: low must be < high, got low = 2, high = 1"},
      {[] { uniform(0.0, inf); }, "uniform: high must be finite, got inf"},
      {[] { uniform_relative(-1.0); }, "uniform_relative: fraction must be >= 0 and finite, got -1"},
      {[] { offset_uniform(nan); }, "offset_uniform: half_width must be >= 0 and finite, got nan"},
      {[] { log_normal(0.0, -1.0); }, "log_normal: sigma_log must be >= 0 and finite, got -1"},
      {[] { constant(inf); }, "constant: value must be finite, got inf"},
      {[] { conical_axis_error(-0.01); }, "conical_axis_error: sigma must be >= 0 and finite, got -0.01"},
      {[] { uniform(0.0, 1.0).quantile(1.5); }, "uniform: the quantile's probability must be in [0, 1], got 1.5"},
      {[&] { conical_axis_error(0.01).sample(stream, Vector3::Zero()); },
       "conical_axis_error: the nominal axis must be non-zero and finite; its squared norm, got 0"},
      {[&] { normal_relative(0.05).sample(stream, nan); },
       "normal_relative: the nominal value must be finite, got nan"},
      {[] { grid_design({0.0, 1.0, 0}); }, "grid_design: axis 0: count must be >= 1, got 0"},
      {[] { grid_design({0.0, 1.0, 2}, {2.0, 1.0, 3}); },
       "grid_design: axis 1: low must be <= high, got low = 2, high = 1"},
      {[] { grid_design({nan, 1.0, 2}); }, "grid_design: axis 0: low must be finite, got nan"},
  };
  for (const auto& [make, expected] : cases) CHECK(invalid_argument_message(make) == expected);
}

// Distribution sets

TEST_CASE("a distribution set samples every bound field and leaves the others nominal") {
  static_assert(TestSet::size() == 7);
  static_assert(TestSet::value_count() == 1 + 4 + 3 + 6 + 3 + 3 + 1);
  static_assert(ParameterDistributions<TestSet, TestParams>);
  static_assert((sampling::check_parameter_distributions<TestSet, TestParams>(), true));
  static_assert(!ParameterDistributions<TestSet, Vector3>);

  const TestParams nominal;
  RandomStream stream(42, 0, StreamId::parameters);
  const TestParams truth = test_set.sample(stream, nominal);
  CHECK(truth.length != nominal.length);
  CHECK(truth.mass == nominal.mass);
  for (std::size_t i = 0; i < 4; ++i) CHECK(truth.links[i] != nominal.links[i]);
  CHECK(truth.axis != nominal.axis);
  CHECK(relatively_close(truth.axis.norm(), 1.0, 1e-15));
  CHECK(truth.axes[0] != nominal.axes[0]);
  CHECK(truth.axes[1] != nominal.axes[1]);
  for (std::size_t i = 0; i < 3; ++i) CHECK(truth.offsets[i] != nominal.offsets[i]);
  for (Eigen::Index i = 0; i < 3; ++i) CHECK(std::abs(truth.position[i] - nominal.position[i]) <= 0.01);
  CHECK((truth.radius >= 0.04 && truth.radius <= 0.06));

  const std::vector<NamedValue> values = test_set.values(truth);
  std::vector<std::string> names;
  for (const NamedValue& v : values) names.push_back(v.name);
  CHECK(names == std::vector<std::string>{"length",      "links[0]",    "links[1]",    "links[2]",    "links[3]",
                                          "axis[0]",     "axis[1]",     "axis[2]",     "axes[0][0]",  "axes[0][1]",
                                          "axes[0][2]",  "axes[1][0]",  "axes[1][1]",  "axes[1][2]",  "offsets[0]",
                                          "offsets[1]",  "offsets[2]",  "position[0]", "position[1]", "position[2]",
                                          "radius"});
  CHECK(values[0].value == truth.length);
  CHECK(values[3].value == truth.links[2]);
  CHECK(values[7].value == truth.axis.z());
  CHECK(values[20].value == truth.radius);
}

TEST_CASE("across particles each field follows its own distribution around its nominal") {
  TestParams nominal;
  nominal.length = 10.0;
  constexpr int particles = 20'000;
  std::vector<double> lengths;
  std::vector<double> link_2;
  std::vector<double> offset_1;
  double second_axis_squared_angles = 0.0;
  for (int index = 0; index < particles; ++index) {
    RandomStream stream(9, static_cast<std::uint64_t>(index), StreamId::parameters);
    const TestParams truth = test_set.sample(stream, nominal);
    lengths.push_back(truth.length);
    link_2.push_back(truth.links[2]);
    offset_1.push_back(truth.offsets[1]);
    second_axis_squared_angles += std::pow(angle_between(truth.axes[1], nominal.axes[1]), 2) / particles;
  }
  check_moments(lengths, 10.0, truncated_sd(0.5, 3.0));  // normal_relative: mu is the nominal
  check_moments(link_2, 0.3, 0.0025);
  check_moments(offset_1, 5.0, 1.0);  // the second of the per-element distributions
  CHECK(relatively_close(std::sqrt(second_axis_squared_angles), 0.02 * std::numbers::sqrt2, 0.02));
}

TEST_CASE("sampling is deterministic: the same key gives bit-identical Params") {
  const TestParams nominal;
  RandomStream first(1234, 17, StreamId::parameters);
  RandomStream second(1234, 17, StreamId::parameters);
  const TestParams a = test_set.sample(first, nominal);
  const TestParams b = test_set.sample(second, nominal);
  CHECK(same_bits(a, b));
  RandomStream other_particle(1234, 18, StreamId::parameters);
  CHECK(!same_bits(a, test_set.sample(other_particle, nominal)));
}

TEST_CASE("an empty set returns the nominal parameters") {
  constexpr auto none = distributions();
  static_assert(decltype(none)::size() == 0);
  RandomStream stream(1, 0, StreamId::parameters);
  const TestParams nominal;
  CHECK(same_bits(none.sample(stream, nominal), nominal));
  CHECK(none.values(nominal).empty());
}

TEST_CASE("a field bound twice or badly named is refused") {
  // The same member twice does not compile (a static_assert in DistributionSet); its predicate:
  using Length = decltype(field<&TestParams::length>("length", normal(1.0, 0.1)));
  using LengthAgain = decltype(field<&TestParams::length>("length_again", uniform(0.9, 1.1)));
  using Mass = decltype(field<&TestParams::mass>("mass", normal(2.0, 0.1)));
  using Radius = decltype(field<&TestParams::radius>("radius", normal(2.0, 0.1)));
  CHECK(sampling::detail::binds_a_member_twice<Length, Mass, LengthAgain>());
  CHECK(!sampling::detail::binds_a_member_twice<Length, Mass, Radius>());

  // Two fields under one name throw at run time (and fail to compile in a constexpr set).
  CHECK(invalid_argument_message([] {
          distributions(field<&TestParams::length>("length", normal(1.0, 0.1)),
                        field<&TestParams::mass>("length", normal(2.0, 0.1)));
        }) == "distributions: field 'length' is bound twice; each bound field needs its own name");
  CHECK(invalid_argument_message([] { field<&TestParams::length>("", normal(1.0, 0.1)); }) ==
        "field: the name of a field must not be empty");
  const auto long_name = [] { field<&TestParams::length>(std::string(64, 'x'), normal(1.0, 0.1)); };
  CHECK(invalid_argument_message(long_name).starts_with("field: the name 'xxx"));

  // A bad nominal is reported with the field's name.
  TestParams nominal;
  nominal.length = std::numeric_limits<double>::infinity();
  RandomStream stream(1, 0, StreamId::parameters);
  CHECK(invalid_argument_message([&] { test_set.sample(stream, nominal); }) ==
        "field 'length': normal_relative: the nominal value must be finite, got inf");
}

// Designs

TEST_CASE("a 3 x 4 grid visits its 12 points row-major, ends exactly on the bounds") {
  constexpr auto grid = grid_design({0.1, 0.3, 3}, {10.0, 40.0, 4});
  static_assert(grid.size() == 12);
  const std::array<double, 3> first_axis{0.1, 0.2, 0.3};
  const std::array<double, 4> second_axis{10.0, 20.0, 30.0, 40.0};
  std::set<std::array<double, 2>> visited;
  for (std::size_t i = 0; i < grid.size(); ++i) {
    const std::array<double, 2> point = grid.point(i);
    CHECK(relatively_close(point[0], first_axis[i / 4], 1e-15));
    CHECK(relatively_close(point[1], second_axis[i % 4], 1e-15));
    CHECK(grid.indices(i) == std::array<std::size_t, 2>{i / 4, i % 4});
    visited.insert(point);
  }
  CHECK(visited.size() == 12);
  CHECK(grid.point(11) == std::array<double, 2>{0.3, 40.0});
  CHECK(grid.point(0) == std::array<double, 2>{0.1, 10.0});
  CHECK(grid.unit_point(6) == std::array<double, 2>{0.5, 2.0 / 3.0});

  CHECK_THROWS_AS(grid.point(12), std::invalid_argument);
  constexpr auto single = grid_design({1.0, 3.0, 1});
  CHECK(single.point(0)[0] == 2.0);
  CHECK(grid_design({0.0, 1.0, 2}, {0.0, 1.0, 3}, {0.0, 1.0, 5}).size() == 30);
}

TEST_CASE("Halton points are stratified in every dimension and in pairs, and not correlated") {
  const auto halton = halton_design(20);
  // In the dimension with base b the first b^m points are the b^m multiples of 1 / b^m, once each
  // (b^m the largest power of b up to 71^2 = 5041: 2^12 points in base 2, b^2 for the 20th base).
  for (std::size_t k = 0; k < 20; ++k) {
    CAPTURE(k);
    const std::uint64_t base = sampling::HaltonDesign::base(k);
    std::uint64_t cells = base;
    while (cells * base <= 5041) cells *= base;
    std::set<long> hit;
    bool on_the_lattice = true;
    for (std::uint64_t i = 0; i < cells; ++i) {
      const double scaled = halton.coordinate(i, k) * static_cast<double>(cells);
      on_the_lattice = on_the_lattice && scaled >= 0.0 && std::abs(scaled - std::round(scaled)) < 1e-9;
      hit.insert(std::lround(scaled));
    }
    CHECK(on_the_lattice);
    CHECK(hit.size() == cells);
    CHECK(*hit.rbegin() == static_cast<long>(cells) - 1);
  }
  // Dimensions 0 and 1 (bases 2 and 3): the first 8 * 9 points fill the 8 x 9 boxes once each.
  std::set<std::pair<long, long>> boxes;
  for (std::uint64_t i = 0; i < 72; ++i) {
    // Base-3 coordinates here are exact multiples of 1/81: round to that lattice before binning.
    boxes.insert({std::lround(halton.coordinate(i, 0) * 8 - 0.5), std::lround(halton.coordinate(i, 1) * 81) / 9});
  }
  CHECK(boxes.size() == 72);
  // Plain Halton starts on lines (correlation 0.86 between some pairs of the first 20 dimensions
  // over 100 points); the scrambled sequence is close to independent pairs.
  double worst_correlation = 0.0;
  constexpr std::uint64_t points = 300;
  for (std::size_t j = 0; j < 20; ++j) {
    for (std::size_t k = j + 1; k < 20; ++k) {
      double sum = 0.0;
      for (std::uint64_t i = 0; i < points; ++i) {
        sum += (halton.coordinate(i, j) - 0.5) * (halton.coordinate(i, k) - 0.5);
      }
      worst_correlation = std::max(worst_correlation, std::abs(sum / static_cast<double>(points) * 12.0));
    }
  }
  CHECK(worst_correlation < 0.25);
  CHECK(halton.point(0) == std::vector<double>(20, 0.0));
  CHECK_THROWS_AS(halton_design(0), std::invalid_argument);
  CHECK_THROWS_AS(halton_design(33), std::invalid_argument);
  CHECK_THROWS_AS(halton.coordinate(std::uint64_t{1} << 32, 0), std::invalid_argument);
  CHECK_THROWS_AS(halton.coordinate(0, 20), std::invalid_argument);
}

TEST_CASE("a Latin hypercube hits every stratum once per dimension") {
  constexpr std::size_t points = 50;
  RandomStream stream(8, 0, StreamId::user);
  const auto design = latin_hypercube(points, 4, stream);
  std::set<std::vector<std::size_t>> orders;  // each dimension's strata, point by point
  for (std::size_t k = 0; k < 4; ++k) {
    std::vector<std::size_t> order;
    for (std::size_t i = 0; i < points; ++i) {
      const double x = design.coordinate(i, k);
      CHECK((x >= 0.0 && x < 1.0));
      CHECK(static_cast<std::size_t>(std::floor(x * points)) == design.stratum(i, k));
      order.push_back(design.stratum(i, k));
    }
    CHECK(std::set<std::size_t>(order.begin(), order.end()).size() == points);
    orders.insert(order);
  }
  // The pairing between dimensions is random: no two dimensions share their order of strata.
  CHECK(orders.size() == 4);
  // The same key draws the same design, another key another.
  RandomStream same_key(8, 0, StreamId::user);
  RandomStream other_key(8, 1, StreamId::user);
  const auto again = latin_hypercube(points, 4, same_key);
  const auto other = latin_hypercube(points, 4, other_key);
  for (std::size_t i = 0; i < points; ++i) CHECK(design.point(i) == again.point(i));
  CHECK(design.point(0) != other.point(0));
  CHECK_THROWS_AS(latin_hypercube(0, 4, stream), std::invalid_argument);
  CHECK_THROWS_AS(design.coordinate(points, 0), std::invalid_argument);
}

TEST_CASE("design fields map unit coordinates through each field's quantile") {
  constexpr auto map = design_fields(field<&TestParams::length>("length", uniform(0.9, 1.1)),
                                     field<&TestParams::links>("links", uniform_relative(0.5)),
                                     field<&TestParams::radius>("radius", offset_uniform(0.01)));
  static_assert(decltype(map)::dimensions() == 6);
  const TestParams nominal;
  const TestParams low = map.params(nominal, std::array{0.0, 0.0, 0.0, 0.0, 0.0, 0.0});
  CHECK(low.length == 0.9);
  CHECK(relatively_close(low.links[3], 0.2, 1e-12));
  CHECK(relatively_close(low.radius, 0.04, 1e-12));
  CHECK(low.mass == nominal.mass);
  const TestParams mixed = map.params(nominal, std::array{0.5, 1.0, 0.25, 0.5, 0.0, 1.0});
  CHECK(relatively_close(mixed.length, 1.0, 1e-12));
  const std::array<double, 4> expected_links{0.15, 0.15, 0.3, 0.2};
  for (std::size_t i = 0; i < 4; ++i) CHECK(relatively_close(mixed.links[i], expected_links[i], 1e-15));
  CHECK(relatively_close(mixed.radius, 0.06, 1e-12));

  // Every Halton point gives parameters within the fields' ranges, named as in traces.
  const auto halton = halton_design(map.dimensions());
  for (std::uint64_t i = 0; i < 100; ++i) {
    const TestParams p = map.params(nominal, halton.point(i));
    CHECK((p.length >= 0.9 && p.length <= 1.1));
    CHECK((p.links[1] >= 0.1 && p.links[1] <= 0.3));
  }
  CHECK(map.values(nominal)[2].name == "links[1]");

  // A grid drives the same map through its unit points.
  const auto grid = grid_design({0.0, 1.0, 3});
  constexpr auto one_field = design_fields(field<&TestParams::length>("length", uniform(0.9, 1.1)));
  CHECK(relatively_close(one_field.params(nominal, grid.unit_point(1)).length, 1.0, 1e-12));

  CHECK(invalid_argument_message([&] { map.params(nominal, std::array{0.5, 0.5}); }) ==
        "design_fields: the point has 2 coordinates, the fields need 6");
  CHECK(invalid_argument_message([&] { map.params(nominal, std::array{1.5, 0.0, 0.0, 0.0, 0.0, 0.0}); }) ==
        "field 'length': uniform: the quantile's probability must be in [0, 1], got 1.5");
}

}  // namespace test_sampling

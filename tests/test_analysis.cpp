// Tests for the analysis layer (analysis.hpp): novel events, contact sequences and their
// clusters, outcome outliers, task-level statistics and parameter sensitivity. The traces are
// built by hand with planted divergences, so the expected findings are known exactly; the
// statistics are checked against hand computations and, for the Wilson interval, against its
// nominal coverage over many simulated binomial experiments.

#include <doctest/doctest.h>

#include "partrace/analysis.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <random>
#include <set>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

namespace test_analysis {

namespace {

using namespace partrace;
using namespace partrace::analysis;
using contact::ContactEventKind;

/// Uniform numbers in [0, 1) from the raw 64-bit output of a fixed-seed Mersenne Twister (the
/// top 53 bits), so the tests do not depend on a library's distribution algorithm.
class Uniform {
 public:
  explicit Uniform(std::uint64_t seed) : engine_(seed) {}
  double operator()() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  /// Uniform in [low, high).
  double between(double low, double high) { return low + (high - low) * (*this)(); }

 private:
  std::mt19937_64 engine_;
};

TraceEvent event_at(double time, ContactEventKind kind, const std::string& shape_a, const std::string& shape_b) {
  TraceEvent event;
  event.time = time;
  event.kind = kind;
  event.shape_a = shape_a;
  event.shape_b = shape_b;
  event.body_a = shape_a + "_link";
  event.body_b = "world";
  event.point = Vector3(time, 0.1, 0.0);
  return event;
}

/// A contact of `foot` with `other` from `begin` for `duration` s: a begin and an end event.
void add_contact(Trace& trace, const std::string& foot, const std::string& other, double begin, double duration = 0.3) {
  trace.events.push_back(event_at(begin, ContactEventKind::begin, foot, other));
  trace.events.push_back(event_at(begin + duration, ContactEventKind::end, foot, other));
}

void sort_events(Trace& trace) {
  std::stable_sort(trace.events.begin(), trace.events.end(),
                   [](const TraceEvent& a, const TraceEvent& b) { return a.time < b.time; });
}

/// The common gait of the synthetic ensemble: LF, RF, LH, RH touch the ground at 0.5, 1.0, 1.5
/// and 2.0 s (each within +-0.05 s), for 0.3 s each. `skip_rh` leaves the last contact out.
Trace walking_trace(std::size_t index, Uniform& uniform, bool skip_rh = false) {
  Trace trace;
  trace.index = index;
  trace.group = 0;
  trace.group_name = "gait";
  trace.end_time = 3.0;
  const char* feet[] = {"LF", "RF", "LH", "RH"};
  for (int k = 0; k < 4; ++k) {
    if (skip_rh && k == 3) continue;
    add_contact(trace, feet[k], "ground", 0.5 * (k + 1) + uniform.between(-0.05, 0.05));
  }
  trace.metrics = {{"final_x", 1.0 + uniform.between(-0.01, 0.01)}, {"energy", 5.0 + uniform.between(-0.1, 0.1)}};
  sort_events(trace);
  return trace;
}

using EventKey = std::tuple<std::size_t, ContactEventKind, std::string>;  // particle, kind, pair

/// Fraction of `found` that is in `planted` (precision) and of `planted` that is found (recall).
template <typename Key>
std::pair<double, double> precision_recall(const std::set<Key>& found, const std::set<Key>& planted) {
  std::size_t hits = 0;
  for (const Key& key : found) hits += planted.count(key);
  const double precision = found.empty() ? 1.0 : static_cast<double>(hits) / static_cast<double>(found.size());
  const double recall = planted.empty() ? 1.0 : static_cast<double>(hits) / static_cast<double>(planted.size());
  return {precision, recall};
}

Trace outcome_trace(std::size_t index, Outcome outcome, double end_time) {
  Trace trace;
  trace.index = index;
  trace.outcome = outcome;
  trace.end_time = end_time;
  return trace;
}

}  // namespace

TEST_CASE("planted novel events, sequences and outcomes are found, and nothing else") {
  Uniform uniform(20240601);
  std::vector<Trace> traces;
  for (std::size_t i = 0; i < 50; ++i) traces.push_back(walking_trace(i, uniform, i == 45));

  std::set<EventKey> planted_events;
  // Rare events on common pairs: a slip and a stick nobody else has at that time.
  traces[5].events.push_back(event_at(1.1, ContactEventKind::slip, "RF", "ground"));
  planted_events.insert({5, ContactEventKind::slip, "RF/ground"});
  traces[12].events.push_back(event_at(1.62, ContactEventKind::stick, "LH", "ground"));
  planted_events.insert({12, ContactEventKind::stick, "LH/ground"});
  // Three particles strike the curb before their RF step: an odd sequence and rare events.
  for (std::size_t i : {40, 41, 42}) {
    add_contact(traces[i], "RF", "curb", 0.8, 0.05);
    planted_events.insert({i, ContactEventKind::begin, "RF/curb"});
    planted_events.insert({i, ContactEventKind::end, "RF/curb"});
  }
  // Particle 20's RF contact flickers (ends for 0.01 s): folded out of its sequence, but the brief
  // end is itself an event at an unusual time.
  const double rf_begin = std::find_if(traces[20].events.begin(), traces[20].events.end(), [](const TraceEvent& e) {
                            return e.pair() == "RF/ground";
                          })->time;
  traces[20].events.push_back(event_at(rf_begin + 0.01, ContactEventKind::end, "RF", "ground"));
  traces[20].events.push_back(event_at(rf_begin + 0.02, ContactEventKind::begin, "RF", "ground"));
  planted_events.insert({20, ContactEventKind::end, "RF/ground"});
  // Two particles of the main cluster end far from the others.
  traces[3].metrics[0].value = 2.0;
  traces[17].metrics[0].value = 2.0;
  for (Trace& trace : traces) sort_events(trace);

  const std::vector<GroupReport> reports = analyse(traces);
  REQUIRE(reports.size() == 1);
  const GroupReport& report = reports.front();
  CHECK(report.particles == 50);
  CHECK(report.name == "gait");

  std::set<EventKey> found_events;
  for (const NovelEvent& event : report.novel_events) {
    found_events.insert({event.particle, event.kind, event.pair});
    CHECK(event.rarity < 0.1);
  }
  const auto [event_precision, event_recall] = precision_recall(found_events, planted_events);
  CHECK(event_precision == 1.0);
  CHECK(event_recall == 1.0);
  CHECK(report.novel_events.size() == planted_events.size());
  for (const NovelEvent& event : report.novel_events) {
    if (event.pair == "RF/curb") CHECK(event.rarity == doctest::Approx(3.0 / 50.0));
    if (event.particle == 5) CHECK(event.location.isApprox(Vector3(1.1, 0.1, 0.0)));
  }

  REQUIRE(report.clusters.size() == 3);
  const SequenceCluster& main = report.clusters[0];
  CHECK(main.size() == 46);
  CHECK_FALSE(main.novel);
  CHECK(main.signature == "{LF/ground, RF/ground, LH/ground, RH/ground}");
  CHECK(std::count(main.particles.begin(), main.particles.end(), 20) == 1);
  std::set<std::vector<std::size_t>> found_novel_clusters;
  for (const SequenceCluster& cluster : report.clusters) {
    if (cluster.novel) found_novel_clusters.insert(cluster.particles);
  }
  const std::set<std::vector<std::size_t>> planted_clusters = {{40, 41, 42}, {45}};
  const auto [cluster_precision, cluster_recall] = precision_recall(found_novel_clusters, planted_clusters);
  CHECK(cluster_precision == 1.0);
  CHECK(cluster_recall == 1.0);
  CHECK(report.clusters[1].signature == "{LF/ground, RF/curb, RF/ground, LH/ground, RH/ground}");
  CHECK(report.clusters[1].representative == 40);
  CHECK(report.clusters[2].signature == "{LF/ground, RF/ground, LH/ground}");

  std::set<std::pair<std::size_t, std::string>> found_outliers;
  for (const OutcomeOutlier& outlier : report.outliers) {
    found_outliers.insert({outlier.particle, outlier.metric});
    CHECK(outlier.cluster == 0);
    CHECK(outlier.value == 2.0);
    CHECK(outlier.score > 3.5);
  }
  const std::set<std::pair<std::size_t, std::string>> planted_outliers = {{3, "final_x"}, {17, "final_x"}};
  const auto [outlier_precision, outlier_recall] = precision_recall(found_outliers, planted_outliers);
  CHECK(outlier_precision == 1.0);
  CHECK(outlier_recall == 1.0);
}

TEST_CASE("chatter: a contact that ends and begins again within the window counts once") {
  Trace trace;
  add_contact(trace, "LF", "ground", 0.50, 0.004);  // flicker: ends at 0.504 ...
  add_contact(trace, "LF", "ground", 0.51, 0.3);    // ... and begins again 6 ms later
  add_contact(trace, "RF", "ground", 1.00, 0.3);
  add_contact(trace, "LF", "ground", 1.50, 0.3);  // a real new step: 0.69 s after the end
  sort_events(trace);
  const ContactSequence sequence = contact_sequence(trace, 0.05);
  CHECK(sequence == ContactSequence{"LF/ground", "RF/ground", "LF/ground"});
  CHECK(signature_text(sequence) == "{LF/ground, RF/ground, LF/ground}");
  // Without a chatter window every begin counts.
  CHECK(contact_sequence(trace, 0.0).size() == 4);
  // A time window keeps the contacts that begin in it; the flicker at 0.51 s stays chatter of the
  // contact that ended at 0.504 s, before the window.
  CHECK(contact_sequence(trace, 0.05, 0.9, 1.6) == ContactSequence{"RF/ground", "LF/ground"});
  CHECK(contact_sequence(trace, 0.05, 0.505, 1.2) == ContactSequence{"RF/ground"});
  CHECK(contact_sequence(trace, 0.0, 0.505, 1.2) == ContactSequence{"LF/ground", "RF/ground"});
  CHECK(signature_text({}) == "{}");
}

TEST_CASE("edit distance counts whole pair tokens, and near-identical long sequences share a cluster") {
  CHECK(edit_distance({"a", "b", "c"}, {"a", "c"}) == 1);
  CHECK(edit_distance({"a", "b", "c"}, {"a", "x", "c"}) == 1);
  CHECK(edit_distance({}, {"a", "b"}) == 2);
  CHECK(edit_distance({"RH/ground", "LH/ground", "RF/obstacle", "RF/ground", "LF/ground"},
                      {"RH/ground", "LH/ground", "RF/ground", "LF/ground"}) == 1);

  // 12 walks of 20 steps and 4 that fell one step short: one cluster, whose medoid is a full walk.
  std::vector<Trace> traces;
  for (std::size_t i = 0; i < 16; ++i) {
    Trace trace;
    trace.index = i;
    const int steps = i < 12 ? 20 : 19;
    for (int step = 0; step < steps; ++step) add_contact(trace, step % 2 == 0 ? "LF" : "RF", "ground", 0.5 * step, 0.3);
    traces.push_back(trace);
  }
  const std::vector<SequenceCluster> clusters = cluster_sequences(all_traces(traces), AnalysisOptions{});
  REQUIRE(clusters.size() == 1);
  CHECK(clusters[0].size() == 16);
  CHECK(clusters[0].sequence.size() == 20);
  CHECK(clusters[0].representative == 0);
  // With no merging the two lengths stay apart, and the short one is a novel quarter.
  AnalysisOptions exact;
  exact.sequence_merge_fraction = 0.0;
  exact.novel_cluster_fraction = 0.3;
  const std::vector<SequenceCluster> apart = cluster_sequences(all_traces(traces), exact);
  REQUIRE(apart.size() == 2);
  CHECK(apart[0].size() == 12);
  CHECK_FALSE(apart[0].novel);
  CHECK(apart[1].size() == 4);
  CHECK(apart[1].novel);
}

TEST_CASE("the banded edit distance agrees with the full dynamic programme") {
  // Reference: the textbook (n+1) x (m+1) table.
  auto reference = [](const std::vector<int>& a, const std::vector<int>& b) {
    std::vector<std::vector<std::size_t>> table(a.size() + 1, std::vector<std::size_t>(b.size() + 1));
    for (std::size_t i = 0; i <= a.size(); ++i) table[i][0] = i;
    for (std::size_t j = 0; j <= b.size(); ++j) table[0][j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
      for (std::size_t j = 1; j <= b.size(); ++j) {
        table[i][j] = std::min({table[i - 1][j] + 1, table[i][j - 1] + 1,
                                table[i - 1][j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
      }
    }
    return table[a.size()][b.size()];
  };
  Uniform uniform(5);
  auto random_sequence = [&] {
    std::vector<int> sequence(static_cast<std::size_t>(uniform() * 13));
    for (int& token : sequence) token = static_cast<int>(uniform() * 3);
    return sequence;
  };
  for (int trial = 0; trial < 2000; ++trial) {
    const std::vector<int> a = random_sequence();
    const std::vector<int> b = random_sequence();
    const std::size_t bound = static_cast<std::size_t>(uniform() * 8);
    const std::size_t exact = reference(a, b);
    REQUIRE(detail::bounded_edit_distance(a, b, bound) == std::min(exact, bound + 1));
    REQUIRE(detail::bounded_edit_distance(a, b, std::max(a.size(), b.size())) == exact);
  }
}

TEST_CASE("robust z-scores use median and MAD, falling back to the mean deviation") {
  // median 3, absolute deviations {2, 1, 0, 1, 97}: MAD 1, so z(100) = 0.6745 * 97.
  const std::vector<double> scores = robust_z_scores({1.0, 2.0, 3.0, 4.0, 100.0});
  CHECK(scores[4] == doctest::Approx(0.6745 * 97.0));
  CHECK(scores[0] == doctest::Approx(-0.6745 * 2.0));
  // Most values equal: MAD 0, mean absolute deviation 10 / 5 = 2, scale 1.253314 * 2.
  const std::vector<double> tied = robust_z_scores({5.0, 5.0, 5.0, 5.0, 15.0});
  CHECK(tied[4] == doctest::Approx(10.0 / (1.253314 * 2.0)));
  CHECK(robust_z_scores({2.0, 2.0, 2.0}) == std::vector<double>{0.0, 0.0, 0.0});
  CHECK(median({4.0, 1.0, 3.0, 2.0}) == 2.5);
}

TEST_CASE("the 95 % Wilson interval covers the true rate in 95 % of binomial experiments") {
  // Known values: 5 of 10 gives [0.2366, 0.7634]; 0 of 10 gives [0, z^2 / (n + z^2)].
  const ProportionInterval half = wilson_interval(5, 10);
  CHECK(half.low == doctest::Approx(0.2366).epsilon(1e-3));
  CHECK(half.high == doctest::Approx(0.7634).epsilon(1e-3));
  const ProportionInterval none = wilson_interval(0, 10);
  CHECK(none.low == 0.0);
  CHECK(none.high == doctest::Approx(z_95 * z_95 / (10.0 + z_95 * z_95)));
  CHECK(wilson_interval(0, 0).low == 0.0);
  CHECK(wilson_interval(0, 0).high == 1.0);

  // At n = 100, p = 0.4 the exact coverage (the binomial probability of the counts whose interval
  // holds p) is 0.948, so 2000 experiments land within 0.95 +- 0.02 with a margin of 3 sigma.
  Uniform uniform(7);
  constexpr double true_rate = 0.4;
  constexpr int trials = 100;
  constexpr int experiments = 2000;
  int covered = 0;
  for (int experiment = 0; experiment < experiments; ++experiment) {
    std::size_t successes = 0;
    for (int trial = 0; trial < trials; ++trial) successes += uniform() < true_rate ? 1 : 0;
    const ProportionInterval interval = wilson_interval(successes, trials);
    if (interval.low <= true_rate && true_rate <= interval.high) ++covered;
  }
  const double coverage = static_cast<double>(covered) / experiments;
  CHECK(coverage >= 0.93);
  CHECK(coverage <= 0.97);
}

TEST_CASE("Kaplan-Meier matches a hand computation with censoring") {
  // Failures at 1, 3, 3, 5; successes censored at 2, 4, 6 (7 traces).
  //   t = 1: 7 at risk, 1 fails -> S = 6/7
  //   t = 2: one censored       -> 5 at risk
  //   t = 3: 5 at risk, 2 fail  -> S = 6/7 * 3/5 = 18/35
  //   t = 4: one censored       -> 2 at risk
  //   t = 5: 2 at risk, 1 fails -> S = 18/35 * 1/2 = 9/35
  //   t = 6: one censored; horizon 6.
  // Restricted mean = 1 * 1 + (6/7) * 2 + (18/35) * 2 + (9/35) * 1 = 1 + 60/35 + 36/35 + 9/35 = 4.
  // Median: S(3) = 18/35 > 1/2, S(5) = 9/35 <= 1/2 -> 5.
  std::vector<Trace> traces = {outcome_trace(0, Outcome::failure, 1.0), outcome_trace(1, Outcome::success, 2.0),
                               outcome_trace(2, Outcome::failure, 3.0), outcome_trace(3, Outcome::failure, 3.0),
                               outcome_trace(4, Outcome::success, 4.0), outcome_trace(5, Outcome::failure, 5.0),
                               outcome_trace(6, Outcome::success, 6.0)};
  const TimeToFailure result = time_to_failure(all_traces(traces));
  CHECK(result.survival.times == std::vector<double>{0.0, 1.0, 3.0, 5.0});
  REQUIRE(result.survival.survival.size() == 4);
  CHECK(result.survival.survival[0] == 1.0);
  CHECK(result.survival.survival[1] == doctest::Approx(6.0 / 7.0));
  CHECK(result.survival.survival[2] == doctest::Approx(18.0 / 35.0));
  CHECK(result.survival.survival[3] == doctest::Approx(9.0 / 35.0));
  CHECK(result.survival.horizon == 6.0);
  CHECK(result.survival.at(2.5) == doctest::Approx(6.0 / 7.0));
  CHECK(result.mean == doctest::Approx(4.0));
  REQUIRE(result.median.has_value());
  CHECK(*result.median == 5.0);

  // Nothing fails: S stays 1, the restricted mean is the horizon, and there is no median.
  std::vector<Trace> all_succeed = {outcome_trace(0, Outcome::success, 8.0), outcome_trace(1, Outcome::success, 8.0)};
  const TimeToFailure none = time_to_failure(all_traces(all_succeed));
  CHECK(none.mean == 8.0);
  CHECK_FALSE(none.median.has_value());
}

TEST_CASE("task outcomes: counts, and a success rate without numerical failures") {
  std::vector<Trace> traces = {outcome_trace(0, Outcome::success, 5.0), outcome_trace(1, Outcome::success, 5.0),
                               outcome_trace(2, Outcome::success, 5.0), outcome_trace(3, Outcome::failure, 2.0),
                               outcome_trace(4, Outcome::numerical_failure, 1.0)};
  const OutcomeCounts counts = count_outcomes(all_traces(traces));
  CHECK(counts.success == 3);
  CHECK(counts.failure == 1);
  CHECK(counts.numerical_failure == 1);
  CHECK(counts.total() == 5);
  const SuccessRate rate = success_rate(counts);
  REQUIRE(rate.rate.has_value());
  CHECK(*rate.rate == 0.75);
  CHECK(rate.ci95.low == doctest::Approx(wilson_interval(3, 4).low));
  CHECK_FALSE(success_rate(OutcomeCounts{0, 0, 2}).rate.has_value());
  // Kinds: the detail before its first ": ", or all of it; numerical failures are not counted.
  traces[0].outcome = Outcome::failure;
  traces[0].outcome_detail = "finger_tap: ball left on the table";
  traces[1].outcome = Outcome::failure;
  traces[1].outcome_detail = "finger_tap: ball on the ground";
  traces[3].outcome_detail = "base roll beyond pi/2";
  traces[4].outcome_detail = "contact_solver_failure: lemke";
  const std::map<std::string, std::size_t> kinds = count_failure_kinds(all_traces(traces));
  CHECK(kinds == std::map<std::string, std::size_t>{{"finger_tap", 2}, {"base roll beyond pi/2", 1}});
}

TEST_CASE("sensitivity ranks a planted driving parameter first, with its direction") {
  // Hand AUC: failures {3, 5} against successes {1, 3, 4}: of the 6 pairs, 3 > 1, 3 = 3 (one
  // half), 3 < 4, and 5 beats all three: (1 + 0.5 + 0 + 3) / 6 = 0.75.
  CHECK(area_under_curve({3.0, 5.0}, {1.0, 3.0, 4.0}) == doctest::Approx(0.75));
  CHECK(area_under_curve({1.0}, {1.0}) == 0.5);
  CHECK_THROWS_AS(area_under_curve({}, {1.0}), std::invalid_argument);

  Uniform uniform(99);
  std::vector<Trace> traces;
  for (std::size_t i = 0; i < 200; ++i) {
    const double drive = uniform();
    Trace trace = outcome_trace(i, drive > 0.7 ? Outcome::failure : Outcome::success, 10.0);
    trace.parameters = {{"noise_a", uniform()},
                        {"drive", drive},
                        {"constant", 1.0},
                        {"margin", 1.0 - drive},
                        {"noise_b", uniform.between(-5.0, 5.0)}};
    traces.push_back(trace);
  }
  // A numerical failure with an extreme value must not take part.
  Trace broken = outcome_trace(200, Outcome::numerical_failure, 1.0);
  broken.parameters = {{"noise_a", 1e9}, {"drive", -1e9}, {"constant", 1.0}, {"margin", 0.0}, {"noise_b", 0.0}};
  traces.push_back(broken);

  const std::vector<ParameterSensitivity> ranking = parameter_sensitivity(all_traces(traces));
  REQUIRE(ranking.size() == 4);  // "constant" is skipped
  CHECK(ranking[0].parameter == "drive");
  CHECK(ranking[0].auc == 1.0);
  CHECK(ranking[0].rank_biserial == 1.0);
  CHECK(ranking[0].direction == Direction::larger_fails);
  CHECK(to_string(ranking[0].direction) == "failures have larger values");
  CHECK(ranking[1].parameter == "margin");
  CHECK(ranking[1].rank_biserial == -1.0);
  CHECK(ranking[1].direction == Direction::smaller_fails);
  CHECK(ranking[0].failures + ranking[0].successes == 200);
  for (std::size_t i = 2; i < ranking.size(); ++i) CHECK(std::abs(ranking[i].rank_biserial) < 0.3);
}

TEST_CASE("analyse splits groups and rejects bad options naming the field") {
  std::vector<Trace> traces = {outcome_trace(0, Outcome::success, 1.0), outcome_trace(1, Outcome::failure, 1.0)};
  traces[1].group = 3;
  traces[1].group_name = "step_height=0.03";
  const std::vector<GroupReport> reports = analyse(traces);
  REQUIRE(reports.size() == 2);
  CHECK(reports[0].group == 0);
  CHECK(reports[1].group == 3);
  CHECK(reports[1].name == "step_height=0.03");
  CHECK(reports[1].outcomes.failure == 1);

  auto rejects = [&](auto change, const char* field) {
    AnalysisOptions options;
    change(options);
    CHECK_THROWS_WITH_AS(analyse(traces, options), doctest::Contains(field), std::invalid_argument);
  };
  rejects([](AnalysisOptions& o) { o.event_window = 0.0; }, "event_window");
  rejects([](AnalysisOptions& o) { o.event_window = std::nan(""); }, "event_window");
  rejects([](AnalysisOptions& o) { o.novel_event_fraction = 1.5; }, "novel_event_fraction");
  rejects([](AnalysisOptions& o) { o.chatter_window = -0.01; }, "chatter_window");
  rejects([](AnalysisOptions& o) { o.sequence_begin = -1.0; }, "sequence_begin");
  rejects([](AnalysisOptions& o) { o.sequence_begin = 0.7; o.sequence_end = 0.25; }, "sequence_end");
  rejects([](AnalysisOptions& o) { o.sequence_merge_fraction = 1.0; }, "sequence_merge_fraction");
  rejects([](AnalysisOptions& o) { o.novel_cluster_fraction = 0.0; }, "novel_cluster_fraction");
  rejects([](AnalysisOptions& o) { o.outlier_threshold = -3.5; }, "outlier_threshold");
  rejects([](AnalysisOptions& o) { o.min_outlier_cluster_size = 2; }, "min_outlier_cluster_size");
  rejects([](AnalysisOptions& o) { o.outlier_metrics = {""}; }, "outlier_metrics");

  std::vector<Trace> duplicated = {outcome_trace(4, Outcome::success, 1.0), outcome_trace(4, Outcome::success, 1.0)};
  CHECK_THROWS_WITH_AS(analyse(duplicated), doctest::Contains("particle index 4"), std::invalid_argument);
}

}  // namespace test_analysis

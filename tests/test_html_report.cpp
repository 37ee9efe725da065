// Body poses for the replay and report.html: poses recorded with the telemetry against the closed
// form of a free-flying ball, a coarser pose period, recording leaves the trace's bits alone (and
// --poses none records none), poses.jsonl round trip, the default selection, the replay's cap,
// the search results on the page, the summary-only fallbacks and the --poses option. The page
// itself is checked in a browser by report_in_browser.sh.

#include <partrace/analysis.hpp>
#include <partrace/io/command_line.hpp>
#include <partrace/io/experiment.hpp>
#include <partrace/io/html_report.hpp>
#include <partrace/io/load_traces.hpp>
#include <partrace/io/pose_file.hpp>
#include <partrace/multibody/model_builder.hpp>
#include <partrace/particle.hpp>
#include <partrace/sampling.hpp>

#include <doctest/doctest.h>

#include "allocation_counter.hpp"

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace test_html_report {

using namespace partrace;
namespace fs = std::filesystem;

namespace {

// A ball on a free joint thrown sideways and spun about z, far above a ground it never reaches,
// beside a fixed box: every pose has a closed form.
struct ThrownBall {
  struct Params {
    double radius = 0.1;  ///< m
  };
  static constexpr double height = 1.0;      ///< m, start
  static constexpr double speed = 0.5;       ///< m/s along x
  static constexpr double spin = 2.0;        ///< rad/s about z
  static World build_world(const Params& params) {
    ModelBuilder builder;
    builder.add_body("ball", "world", JointSpec::free("float"), point_mass(1.0, Vector3::Zero(), params.radius));
    Model model = builder.build();
    geometry::CollisionModel collision(model);
    collision.add({"ball", 0, {}, geometry::Sphere::make(params.radius), {0.5, 0.0}});
    collision.add({"ground", world_index, Transform::from_translation({0, 0, -50}), geometry::HalfSpace{}, {0.5, 0.0}});
    collision.add({"crate", world_index, {rotation_z(0.3), Vector3(2, 0, -49.5)}, geometry::Box::make({0.5, 0.4, 0.5}), {0.5, 0.0}});
    return World(std::move(model), std::move(collision));
  }
  static State initial_state(const Params&, const World& world) {
    State state = State::neutral(world.model());
    state.q(2) = height;
    state.v(2) = spin;   // angular velocity, body frame
    state.v(3) = speed;  // linear velocity, world frame
    return state;
  }
  static std::vector<std::string> channel_names() { return {"z"}; }
  static void record(const World&, const State& x, double, std::span<double> channels) { channels[0] = x.q(2); }
  static std::optional<std::string> failure(const World&, const State&, double) { return std::nullopt; }
};

struct NoControl {
  explicit NoControl(const ThrownBall::Params&) {}
  double period() const { return 0.01; }
  void control(const SensorReadings&, Eigen::Ref<Eigen::VectorXd>) {}
};

constexpr auto radius_uncertainty = distributions(field<&ThrownBall::Params::radius>("radius", uniform(0.05, 0.15)));
using BallParticle = Particle<ThrownBall, decltype(radius_uncertainty), NoControl>;

ParticleOptions ball_options(bool record_poses = true) {
  ParticleOptions options;
  options.duration = 0.5;
  options.time_step = 1e-3;
  options.telemetry_period = 0.01;
  options.record_poses = record_poses;
  return options;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

fs::path scratch_folder(const std::string& name) {
  const fs::path folder = fs::temp_directory_path() / ("partrace_html_report_" + name);
  fs::remove_all(folder);
  fs::create_directories(folder);
  return folder;
}

std::string read_text(const fs::path& path) {
  std::ifstream input(path, std::ios::binary);
  std::ostringstream text;
  text << input.rdbuf();
  return text.str();
}

Trace trace_with(std::size_t index, int group, Outcome outcome) {
  Trace trace;
  trace.index = index;
  trace.group = group;
  trace.group_name = std::string("g").append(std::to_string(group));  // not "g" + ...: GCC 12 warns falsely (-Wrestrict)
  trace.outcome = outcome;
  return trace;
}

}  // namespace

TEST_CASE("body poses are recorded at the telemetry samples and match the thrown ball's closed form") {
  ParticleOptions every_sample = ball_options();
  every_sample.pose_period = every_sample.telemetry_period;
  const BallParticle particle(radius_uncertainty, {}, every_sample);
  const Trace trace = particle.run(5, 0);
  REQUIRE(trace.outcome == Outcome::success);
  const BodyPoses& poses = trace.poses;
  REQUIRE(poses.body_names == std::vector<std::string>{"ball"});
  REQUIRE(poses.sample_count() == trace.telemetry.sample_count());
  REQUIRE(poses.sample_count() == 51);
  REQUIRE(poses.values.size() == 51 * BodyPoses::floats_per_pose);
  const double g = standard_gravity;
  const double h = 1e-3;
  for (std::size_t sample = 0; sample < poses.sample_count(); ++sample) {
    CHECK(same_bits(poses.times[sample], trace.telemetry.times[sample]));
    const double t = poses.times[sample];
    const double steps = std::round(t / h);
    const float* pose = poses.pose(sample, 0);
    // Semi-implicit Euler under gravity: z_n = z_0 - g h^2 n (n + 1) / 2; constant x velocity and
    // spin are integrated exactly. Tolerances: float32 rounding of values near 1.
    CHECK(std::abs(pose[0] - ThrownBall::speed * t) < 2e-7);
    CHECK(std::abs(pose[1]) < 1e-7);
    CHECK(std::abs(pose[2] - (ThrownBall::height - g * h * h * steps * (steps + 1) / 2)) < 1e-6);
    const double angle = ThrownBall::spin * t;
    CHECK(std::abs(pose[3] - std::cos(angle / 2)) < 1e-6);
    CHECK(std::abs(pose[4]) < 1e-7);
    CHECK(std::abs(pose[5]) < 1e-7);
    CHECK(std::abs(pose[6] - std::sin(angle / 2)) < 1e-6);
  }
  REQUIRE(poses.shapes.size() == 3);
  CHECK(poses.shapes[0].type == "sphere");
  CHECK(poses.shapes[0].body == 0);
  CHECK(poses.shapes[0].size == std::vector<double>{*trace.parameter("radius")});
  CHECK(poses.shapes[1].type == "half_space");
  CHECK(poses.shapes[1].body == -1);
  CHECK(poses.shapes[1].position.z() == -50.0);
  CHECK(poses.shapes[2].type == "box");
  CHECK(poses.shapes[2].size == std::vector<double>{0.5, 0.4, 0.5});
  // The crate's rotation of 0.3 rad about z as a quaternion (w, x, y, z).
  CHECK(poses.shapes[2].quaternion(0) == doctest::Approx(std::cos(0.15)).epsilon(1e-12));
  CHECK(poses.shapes[2].quaternion(3) == doctest::Approx(std::sin(0.15)).epsilon(1e-12));
}

TEST_CASE("a coarser pose period keeps every n-th telemetry sample and the end, and is validated") {
  ParticleOptions options = ball_options();
  options.duration = 0.505;  // ends between two samples: the end state is recorded too
  options.pose_period = 0.035;  // 3.5 telemetry periods: every 3rd sample
  const Trace trace = BallParticle(radius_uncertainty, {}, options).run(5, 0);
  const BodyPoses& poses = trace.poses;
  REQUIRE(trace.telemetry.sample_count() == 51);
  REQUIRE(poses.sample_count() == 17 + 1);
  for (std::size_t sample = 0; sample < 17; ++sample) CHECK(same_bits(poses.times[sample], trace.telemetry.times[3 * sample]));
  CHECK(same_bits(poses.times.back(), trace.end_time));
  CHECK(trace.end_time == doctest::Approx(0.505).epsilon(1e-12));
  // The end pose is the final state's (float32 of the free joint's position).
  CHECK(poses.pose(17, 0)[0] == static_cast<float>(trace.final_state[0]));
  CHECK(poses.pose(17, 0)[2] == static_cast<float>(trace.final_state[2]));
  // The default of 1/30 s keeps every 3rd of 10 ms samples; a period finer than the telemetry's keeps them all.
  CHECK(BallParticle(radius_uncertainty, {}, ball_options()).run(5, 0).poses.sample_count() == 17 + 1);
  options.pose_period = 1e-4;
  CHECK(BallParticle(radius_uncertainty, {}, options).run(5, 0).poses.sample_count() == 51 + 1);
  for (double bad : {0.0, -0.1, std::nan("")}) {
    options.pose_period = bad;
    CHECK_THROWS_WITH_AS(BallParticle(radius_uncertainty, {}, options), doctest::Contains("pose_period"), std::invalid_argument);
  }
}

TEST_CASE("recording a pose allocates nothing once the recorder has reserved its samples") {
  const World world = ThrownBall::build_world({});
  State state = ThrownBall::initial_state({}, world);
  BodyPoses poses;
  detail::PoseRecorder recorder(world, poses, 20);
  {
    const test::AllocationCounter allocations;
    for (int sample = 0; sample < 20; ++sample) {
      state.q(0) = 0.01 * sample;
      recorder.record(state, 0.01 * sample);
    }
    CHECK(allocations.count() == 0);
  }
  REQUIRE(poses.sample_count() == 20);
  CHECK(poses.pose(19, 0)[0] == doctest::Approx(0.19).epsilon(1e-6));
}

TEST_CASE("recording poses leaves the trace's bits alone, on any thread count") {
  const BallParticle with(radius_uncertainty, {}, ball_options(true));
  const BallParticle without(radius_uncertainty, {}, ball_options(false));
  const Trace a = with.run(9, 3);
  const Trace b = without.run(9, 3);
  CHECK(b.poses.empty());
  CHECK(b.poses.shapes.empty());
  REQUIRE(a.telemetry.values.size() == b.telemetry.values.size());
  for (std::size_t i = 0; i < a.telemetry.values.size(); ++i) REQUIRE(same_bits(a.telemetry.values[i], b.telemetry.values[i]));
  REQUIRE(a.final_state.size() == b.final_state.size());
  for (std::size_t i = 0; i < a.final_state.size(); ++i) CHECK(same_bits(a.final_state[i], b.final_state[i]));
  const Ensemble<BallParticle> ensemble(with, 4, 9);
  const std::vector<Trace> one = ensemble.run({.threads = 1});
  const std::vector<Trace> two = ensemble.run({.threads = 2});
  REQUIRE(one.size() == 4);
  REQUIRE(two.size() == 4);
  for (std::size_t k = 0; k < one.size(); ++k) CHECK(one[k].poses.values == two[k].poses.values);
  // --poses none hands the ensemble over without recording: no poses, the same bits otherwise.
  const Ensemble<BallParticle> unrecorded = io::detail::without_pose_recording(ensemble);
  REQUIRE(unrecorded.groups().size() == 1);
  CHECK_FALSE(unrecorded.groups()[0].particle.options().record_poses);
  CHECK(unrecorded.size() == ensemble.size());
  const std::vector<Trace> plain = unrecorded.run({.threads = 2});
  REQUIRE(plain.size() == 4);
  for (std::size_t k = 0; k < plain.size(); ++k) {
    CHECK(plain[k].poses.empty());
    REQUIRE(plain[k].telemetry.values.size() == one[k].telemetry.values.size());
    for (std::size_t i = 0; i < plain[k].telemetry.values.size(); ++i) {
      REQUIRE(same_bits(plain[k].telemetry.values[i], one[k].telemetry.values[i]));
    }
    CHECK(plain[k].parameters.front().value == one[k].parameters.front().value);
  }
}

TEST_CASE("poses.jsonl reads back to the float, and keeps only the selected traces") {
  const fs::path folder = scratch_folder("round_trip");
  const Ensemble<BallParticle> ensemble(BallParticle(radius_uncertainty, {}, ball_options()), 3, 4);
  const std::vector<Trace> traces = ensemble.run();
  {
    io::PoseFile poses(folder, io::PoseRecording::all);
    for (const Trace& trace : traces) poses.append(trace);
  }
  std::vector<io::RecordedPoses> loaded = io::load_poses(folder);
  REQUIRE(loaded.size() == 3);
  for (std::size_t k = 0; k < 3; ++k) {
    const BodyPoses& original = traces[k].poses;
    const BodyPoses& read = loaded[k].poses;
    CHECK(loaded[k].index == traces[k].index);
    CHECK(read.body_names == original.body_names);
    CHECK(read.body_parents == std::vector<int>{-1});
    CHECK(read.values == original.values);
    REQUIRE(read.times.size() == original.times.size());
    for (std::size_t i = 0; i < read.times.size(); ++i) CHECK(same_bits(read.times[i], original.times[i]));
    REQUIRE(read.shapes.size() == original.shapes.size());
    for (std::size_t s = 0; s < read.shapes.size(); ++s) {
      CHECK(read.shapes[s].name == original.shapes[s].name);
      CHECK(read.shapes[s].size == original.shapes[s].size);
      CHECK(read.shapes[s].position == original.shapes[s].position);
      CHECK(read.shapes[s].quaternion == original.shapes[s].quaternion);
    }
  }
  io::PoseFile reopened(folder, io::PoseRecording::automatic, {traces[0], traces[2]});
  loaded = io::load_poses(folder);
  REQUIRE(loaded.size() == 2);
  CHECK(loaded[0].index == 0);
  CHECK(loaded[1].index == 2);
  reopened.keep({{0, 2}});
  loaded = io::load_poses(folder);
  REQUIRE(loaded.size() == 1);
  CHECK(loaded[0].index == 2);
  io::PoseFile none(folder, io::PoseRecording::none);
  CHECK_FALSE(fs::exists(folder / io::poses_file_name));
  CHECK(io::load_poses(folder).empty());
}

TEST_CASE("the default selection keeps the nominal, the failures, the divergent and a capped sample") {
  std::vector<Trace> traces;
  for (std::size_t i = 0; i < 40; ++i) traces.push_back(trace_with(i, i < 30 ? 0 : 1, i == 7 || i == 33 ? Outcome::failure : Outcome::success));
  std::vector<analysis::GroupReport> reports(2);
  reports[0].group = 0;
  reports[1].group = 1;
  analysis::SequenceCluster common;
  common.representative = 5;
  analysis::SequenceCluster rare;
  rare.particles = {11, 12};
  rare.representative = 11;
  rare.novel = true;
  reports[0].clusters = {common, rare};
  reports[0].outliers.push_back({.particle = 20});
  reports[1].novel_events.push_back({.particle = 38});
  const std::set<io::PoseKey> selected = io::pose_selection(traces, reports, io::PoseRecording::automatic, 4);
  for (const io::PoseKey& key : {io::PoseKey{0, 0}, {0, 5}, {0, 7}, {0, 11}, {0, 12}, {0, 20}, {1, 30}, {1, 33}, {1, 38}}) {
    CHECK(selected.contains(key));
  }
  // 6 chosen + 4 sampled in group 0, 3 + 4 in group 1.
  CHECK(selected.size() == 17);
  CHECK(io::pose_selection(traces, reports, io::PoseRecording::all).size() == 40);
  CHECK(io::pose_selection(traces, reports, io::PoseRecording::none).empty());
}

TEST_CASE("the replay takes each group's nominal, then the failures, the divergent and the rest, groups in turn") {
  std::vector<Trace> traces;
  for (std::size_t i = 0; i < 12; ++i) traces.push_back(trace_with(i, i < 8 ? 0 : 1, i == 6 || i == 3 || i == 10 ? Outcome::failure : Outcome::success));
  std::vector<analysis::GroupReport> reports(2);
  reports[0].group = 0;
  reports[1].group = 1;
  reports[0].outliers.push_back({.particle = 5});
  reports[1].novel_events.push_back({.particle = 11});
  const std::vector<io::PoseKey> order = io::detail::replay_priority(traces, reports);
  const std::vector<io::PoseKey> expected{{0, 0}, {1, 8},                   // nominal
                                          {0, 3}, {1, 10}, {0, 6},          // failures, groups in turn
                                          {0, 5}, {1, 11},                  // divergent
                                          {0, 1}, {1, 9}, {0, 2}, {0, 4}, {0, 7}};
  CHECK(order == expected);
}

TEST_CASE("report.html shows the search results of summary.json") {
  const fs::path folder = scratch_folder("search");
  const Ensemble<BallParticle> ensemble(BallParticle(radius_uncertainty, {}, ball_options(false)), 3, 2);
  const std::vector<Trace> traces = ensemble.run();
  const std::vector<analysis::GroupReport> reports = analysis::analyse(traces);
  const io::RunDescription run{"thrown_ball", 2, {}};
  io::write_summary(folder, io::summary_json(run, traces, reports));
  io::GroupSearch searched;
  searched.group = 0;
  searched.failure_probability.emplace();
  searched.failure_probability->method = "subset";
  searched.failure_probability->estimate = 0.0123;
  searched.failure_probability->cv = 0.25;
  searched.failure_probability->ci95 = {0.0075, 0.0201};
  searched.failure_probability->simulations = 1900;
  searched.parameter_names = {"radius"};
  search::BoundaryPoint boundary;
  boundary.point = {0.0875};
  boundary.inside_label = "success";
  boundary.outside_label = "failure";
  boundary.evaluations = 9;
  searched.boundaries = {boundary};
  io::add_search_results(folder, {searched});
  io::write_html_report(folder, run, traces, reports);
  const std::string html = read_text(folder / io::html_report_file_name);
  const std::string opening = "<script type=\"application/json\" id=\"partrace-report\">";
  const std::size_t start = html.find(opening);
  REQUIRE(start != std::string::npos);
  const std::size_t end = html.find("</script>", start);
  const auto data = nlohmann::ordered_json::parse(html.substr(start + opening.size(), end - start - opening.size()));
  const auto& search = data.at("groups").at(0).at("search");
  const auto& estimate = search.at("failure_probability");
  CHECK(estimate.at("method") == "subset");
  CHECK(estimate.at("estimate").get<double>() == 0.0123);
  CHECK(estimate.at("cv").get<double>() == 0.25);
  CHECK(estimate.at("ci95").at(0).get<double>() == 0.0075);
  CHECK(estimate.at("ci95").at(1).get<double>() == 0.0201);
  CHECK(estimate.at("simulations").get<std::size_t>() == 1900);
  CHECK_FALSE(estimate.contains("failing"));  // the samples stay in summary.json
  REQUIRE(search.at("boundaries").size() == 1);
  CHECK(search.at("boundaries").at(0).at("point").at("radius").get<double>() == 0.0875);
  CHECK(search.at("boundaries").at(0).at("outside") == "failure");
  CHECK(html.find("Search: failure probability") != std::string::npos);  // the script's table
  CHECK(html.find("Search: boundary points") != std::string::npos);
  // A folder whose summary.json holds no search shows none.
  io::write_summary(folder, io::summary_json(run, traces, reports));
  io::write_html_report(folder, run, traces, reports);
  CHECK(read_text(folder / io::html_report_file_name).find("\"search\"") == std::string::npos);
}

TEST_CASE("report.html: the replay with three.js and poses, otherwise a summary saying why") {
  const fs::path folder = scratch_folder("page");
  const Ensemble<BallParticle> ensemble(BallParticle(radius_uncertainty, {}, ball_options()), 4, 2);
  std::vector<Trace> traces = ensemble.run();
  traces[1].group_name = "</script><b>";  // must not end the data block
  const std::vector<analysis::GroupReport> reports = analysis::analyse(traces);
  const io::RunDescription run{"thrown_ball", 2, {}};

  io::HtmlReport page = io::write_html_report(folder, run, traces, reports);
  CHECK_FALSE(page.replay);
  CHECK(page.why_no_replay.find("no poses.jsonl") != std::string::npos);
  std::string html = read_text(folder / io::html_report_file_name);
  CHECK(html.find("partrace-report") != std::string::npos);
  CHECK(html.find("id=\"partrace-poses\"") == std::string::npos);
  CHECK(html.find("<\\/script><b>") != std::string::npos);
  CHECK(html.find("</script><b>") == std::string::npos);

  {
    io::PoseFile poses(folder, io::PoseRecording::all);
    for (const Trace& trace : traces) poses.append(trace);
  }
  page = io::write_html_report(folder, run, traces, reports, {.three_js_directory = folder / "nowhere"});
  CHECK_FALSE(page.replay);
  CHECK(page.why_no_replay.find("three.js") != std::string::npos);

  const io::HtmlReportOptions installed;
  if (installed.three_js_directory.empty() || !fs::exists(installed.three_js_directory / "build" / "three.min.js")) {
    MESSAGE("libjs-three is not installed: the replay page is not checked here");
    return;
  }
  page = io::write_html_report(folder, run, traces, reports);
  CHECK(page.replay);
  CHECK(page.replayed == 4);
  CHECK(page.bytes == fs::file_size(folder / io::html_report_file_name));
  html = read_text(folder / io::html_report_file_name);
  CHECK(html.find("id=\"partrace-poses\"") != std::string::npos);
  CHECK(html.find("OrbitControls") != std::string::npos);
  CHECK(html.find("src=\"http") == std::string::npos);  // nothing fetched at view time
  CHECK(html.find("were left out") == std::string::npos);

  // A cap of 2: the nominal and the failure are kept, and the page says 2 were left out.
  traces[2].outcome = Outcome::failure;
  page = io::write_html_report(folder, run, traces, reports, {.max_replayed_traces = 2});
  CHECK(page.replayed == 2);
  CHECK(page.left_out == 2);
  html = read_text(folder / io::html_report_file_name);
  CHECK(html.find("holds 2 of the 4 traces") != std::string::npos);
  CHECK(html.find("2 were left out") != std::string::npos);
  const std::size_t poses_block = html.find("id=\"partrace-poses\"");
  REQUIRE(poses_block != std::string::npos);
  const std::string embedded = html.substr(poses_block, html.find("</script>", poses_block) - poses_block);
  CHECK(embedded.find("{\"index\":0,") != std::string::npos);
  CHECK(embedded.find("{\"index\":2,") != std::string::npos);
  CHECK(embedded.find("{\"index\":1,") == std::string::npos);
  CHECK(embedded.find("{\"index\":3,") == std::string::npos);
}

TEST_CASE("base64 of floats round-trips every padding, and broken text is refused") {
  for (std::size_t count : {0u, 1u, 2u, 3u, 7u}) {
    std::vector<float> values;
    for (std::size_t i = 0; i < count; ++i) values.push_back(static_cast<float>(i) * -1.25e-3f + 3.0f);
    const std::string text = io::detail::floats_to_base64(values);
    CHECK(text.size() % 4 == 0);
    CHECK(io::detail::base64_to_floats(text) == values);
  }
  // "Man" is the RFC 4648 example.
  const std::uint8_t man[] = {'M', 'a', 'n'};
  CHECK(io::detail::bytes_to_base64(man) == "TWFu");
  CHECK_FALSE(io::detail::base64_to_floats("AAA"));
  CHECK_FALSE(io::detail::base64_to_floats("AA=A"));
  CHECK_FALSE(io::detail::base64_to_floats("AAAA"));  // 3 bytes: not a whole float
}

TEST_CASE("--poses takes auto, all or none") {
  const char* all[] = {"program", "--poses", "all"};
  io::CommandLine parsed("program", "a test");
  CHECK(parsed.options().poses == io::PoseRecording::automatic);
  CHECK(parsed.parse(3, all).status == io::ParseStatus::run);
  CHECK(parsed.options().poses == io::PoseRecording::all);
  const char* bad[] = {"program", "--poses=sometimes"};
  io::CommandLine refused("program", "a test");
  const io::ParseResult result = refused.parse(2, bad);
  CHECK(result.status == io::ParseStatus::usage_error);
  CHECK(result.option == "--poses");
  CHECK(result.message.find("sometimes") != std::string::npos);
}

}  // namespace test_html_report

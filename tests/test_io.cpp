// Tests for the io layer (io.hpp): the output folder written trace by trace (from several
// threads), read back bit for bit; summary.json and its keys; tolerance of an interrupted write
// and clear errors for broken or foreign folders; resuming; the plots; the shared command line;
// the progress line.

#include <doctest/doctest.h>

#include "partrace/analysis.hpp"
#include "partrace/io.hpp"

#include <nlohmann/json.hpp>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

namespace test_io {

namespace {

using namespace partrace;
namespace fs = std::filesystem;

/// A fresh folder under the system's temporary directory, removed with everything in it at the end.
class ScratchFolder {
 public:
  ScratchFolder() {
    static std::atomic<int> counter{0};
    const auto stamp = std::chrono::steady_clock::now().time_since_epoch().count();
    path_ = fs::temp_directory_path() / ("partrace_test_io_" + std::to_string(stamp) + "_" + std::to_string(counter++));
    fs::create_directories(path_);
  }
  ~ScratchFolder() {
    std::error_code ignored;
    fs::remove_all(path_, ignored);
  }
  ScratchFolder(const ScratchFolder&) = delete;
  ScratchFolder& operator=(const ScratchFolder&) = delete;
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

/// A trace full of awkward values: doubles that need 17 digits, a comma and a quote in names, a
/// NaN and infinities, and per-index differences.
Trace sample_trace(std::size_t index) {
  Trace trace;
  trace.index = index;
  trace.group = static_cast<int>(index % 2);
  trace.group_name = trace.group == 0 ? "plan \"A\"" : "plan B";
  trace.parameters = {{"leg_length", 1.0 + 0.1 * static_cast<double>(index) + 1e-16},
                      {"link_length[3]", 0.1 + 0.2},
                      {"foot_radius", 1.0 / 3.0 * static_cast<double>(index + 1)}};
  trace.metrics = {{"final_x", std::nextafter(2.0, 3.0) * static_cast<double>(index)}, {"residual", 1e-300}};
  trace.final_state = {0.1, -0.0, std::numeric_limits<double>::infinity(), 6.02214076e23};
  trace.telemetry.channel_names = {"roll", "pitch, deg"};
  for (int sample = 0; sample < 5; ++sample) {
    const double time = 0.01 * sample;
    trace.telemetry.times.push_back(time);
    trace.telemetry.values.push_back(std::sin(time + static_cast<double>(index)));
    trace.telemetry.values.push_back(std::exp(-time) / 7.0);
  }
  for (int k = 0; k < 3; ++k) {
    TraceEvent event;
    event.time = 0.5 * k + 1e-3 * static_cast<double>(index);
    event.kind = k == 1 ? contact::ContactEventKind::slip : contact::ContactEventKind::begin;
    event.shape_a = k == 2 ? "RF_foot" : "LF,foot";
    event.shape_b = "ground";
    event.body_a = "leg";
    event.body_b = "world";
    event.point = Vector3(0.1 * k, -1.0 / 7.0, 1e-9);
    event.normal = Vector3(0.0, 0.6, 0.8);
    event.impulse = 0.3 / (k + 1);
    trace.events.push_back(event);
  }
  trace.outcome = index % 3 == 0 ? Outcome::failure : Outcome::success;
  trace.end_time = 0.04 + 1e-3 * static_cast<double>(index);
  if (index % 3 == 0) trace.outcome_detail = "roll beyond pi/2";
  if (index == 4) {
    trace.outcome = Outcome::numerical_failure;
    trace.outcome_detail = "contact_solver_failure: lemke did not converge";
    trace.metrics[1].value = std::numeric_limits<double>::quiet_NaN();
  }
  return trace;
}

bool same_double(double a, double b) {
  return (std::isnan(a) && std::isnan(b)) || (a == b && std::signbit(a) == std::signbit(b));
}

void check_equal(const Trace& read, const Trace& written) {
  CHECK(read.index == written.index);
  CHECK(read.group == written.group);
  CHECK(read.group_name == written.group_name);
  CHECK(read.outcome == written.outcome);
  CHECK(read.outcome_detail == written.outcome_detail);
  CHECK(read.end_time == written.end_time);
  REQUIRE(read.parameters.size() == written.parameters.size());
  for (std::size_t i = 0; i < read.parameters.size(); ++i) {
    CHECK(read.parameters[i].name == written.parameters[i].name);
    CHECK(read.parameters[i].value == written.parameters[i].value);
  }
  REQUIRE(read.metrics.size() == written.metrics.size());
  for (std::size_t i = 0; i < read.metrics.size(); ++i) {
    CHECK(read.metrics[i].name == written.metrics[i].name);
    CHECK(same_double(read.metrics[i].value, written.metrics[i].value));
  }
  REQUIRE(read.final_state.size() == written.final_state.size());
  for (std::size_t i = 0; i < read.final_state.size(); ++i)
    CHECK(same_double(read.final_state[i], written.final_state[i]));
  CHECK(read.telemetry.channel_names == written.telemetry.channel_names);
  CHECK(read.telemetry.times == written.telemetry.times);
  CHECK(read.telemetry.values == written.telemetry.values);
  REQUIRE(read.events.size() == written.events.size());
  for (std::size_t i = 0; i < read.events.size(); ++i) {
    const TraceEvent& a = read.events[i];
    const TraceEvent& b = written.events[i];
    CHECK(a.time == b.time);
    CHECK(a.kind == b.kind);
    CHECK(a.shape_a == b.shape_a);
    CHECK(a.shape_b == b.shape_b);
    CHECK(a.body_a == b.body_a);
    CHECK(a.body_b == b.body_b);
    CHECK(a.point == b.point);
    CHECK(a.normal == b.normal);
    CHECK(a.impulse == b.impulse);
  }
}

io::RunDescription walker_run() {
  io::RunDescription run;
  run.experiment = "synthetic_walker";
  run.seed = 18446744073709551615ULL;
  run.configuration = {{"particles", 6}, {"duration", 0.05}, {"controller", "passive"}};
  return run;
}

/// Writes traces 0 .. count-1 to a folder at `directory`.
std::vector<Trace> write_folder(const fs::path& directory, std::size_t count) {
  io::OutputFolder folder(directory, walker_run());
  std::vector<Trace> traces;
  for (std::size_t i = 0; i < count; ++i) {
    traces.push_back(sample_trace(i));
    folder.append(traces.back());
  }
  return traces;
}

std::vector<std::string> read_lines(const fs::path& path) {
  std::ifstream input(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(input, line);) lines.push_back(line);
  return lines;
}

void write_lines(const fs::path& path, const std::vector<std::string>& lines) {
  std::ofstream output(path, std::ios::trunc);
  for (const std::string& line : lines) output << line << '\n';
}

void append_text(const fs::path& path, const std::string& text) {
  std::ofstream output(path, std::ios::app);
  output << text;
}

/// The message of the std::runtime_error that `load_run(directory)` throws, or "" when it does not.
std::string load_error(const fs::path& directory) {
  try {
    io::load_run(directory);
  } catch (const std::runtime_error& error) {
    return error.what();
  }
  return "";
}

io::ParseResult parse(io::CommandLine& command_line, std::vector<const char*> arguments) {
  arguments.insert(arguments.begin(), "experiment");
  return command_line.parse(static_cast<int>(arguments.size()), arguments.data());
}

}  // namespace

TEST_CASE("an output folder written from several threads reads back bit for bit") {
  ScratchFolder scratch;
  std::vector<Trace> written;
  for (std::size_t i = 0; i < 24; ++i) written.push_back(sample_trace(i));
  {
    io::OutputFolder folder(scratch.path() / "run", walker_run());
    std::vector<std::thread> workers;
    for (std::size_t worker = 0; worker < 4; ++worker) {
      workers.emplace_back([&, worker] {
        for (std::size_t i = worker; i < written.size(); i += 4) folder.append(written[i]);
      });
    }
    for (std::thread& thread : workers) thread.join();
  }
  const io::LoadedRun loaded = io::load_run(scratch.path() / "run");
  CHECK(loaded.warnings.empty());
  CHECK(loaded.run.experiment == "synthetic_walker");
  CHECK(loaded.run.seed == 18446744073709551615ULL);
  CHECK(loaded.run.configuration.at("controller") == "passive");
  CHECK(loaded.channels == std::vector<std::string>{"roll", "pitch, deg"});
  REQUIRE(loaded.traces.size() == written.size());
  // load_run orders by (group, index): evens (group 0) first.
  for (const Trace& trace : loaded.traces) check_equal(trace, written[trace.index]);
  CHECK(loaded.traces.front().index == 0);
  CHECK(loaded.traces.back().index == 23);
  CHECK(loaded.traces.back().group == 1);

  const std::vector<std::string> events = read_lines(scratch.path() / "run" / "events.csv");
  CHECK(events.front() == "index,group,time,kind,shape_a,shape_b,body_a,body_b,x,y,z,nx,ny,nz,impulse");
  CHECK(events.size() == 1 + 24 * 3);
  CHECK(read_lines(scratch.path() / "run" / "traces.csv").front() == "index,group,time,roll,\"pitch, deg\"");
}

TEST_CASE("summary.json parses and has every key of the schema") {
  ScratchFolder scratch;
  io::OutputFolder folder(scratch.path(), walker_run());
  std::vector<Trace> traces;
  for (std::size_t i = 0; i < 6; ++i) {
    traces.push_back(sample_trace(i));
    folder.append(traces.back());
  }
  const std::vector<analysis::GroupReport> reports = analysis::analyse(traces);
  io::PlotOptions plots;
  plots.render = false;
  const io::FinishReport finished = folder.finish(traces, reports, plots);
  CHECK(finished.summary == scratch.path() / "summary.json");
  CHECK_FALSE(fs::exists(scratch.path() / "summary.json.partial"));

  std::ifstream input(scratch.path() / "summary.json");
  const nlohmann::json summary = nlohmann::json::parse(input);
  for (const char* key : {"partrace_version", "experiment", "configuration", "seed", "groups", "traces"}) {
    CHECK_MESSAGE(summary.contains(key), key);
  }
  CHECK(summary["partrace_version"] == io::version_text());
  CHECK(summary["seed"].get<std::uint64_t>() == 18446744073709551615ULL);
  CHECK(summary["configuration"]["duration"] == 0.05);
  REQUIRE(summary["groups"].size() == 2);
  for (const auto& group : summary["groups"]) {
    for (const char* key : {"group", "name", "particles", "outcomes", "failure_kinds", "success_rate", "success_ci95",
                            "time_to_failure", "sequence_clusters", "novel_events", "outliers", "sensitivity"}) {
      CHECK_MESSAGE(group.contains(key), key);
    }
    for (const char* key : {"success", "failure", "numerical_failure"}) CHECK(group["outcomes"].contains(key));
    CHECK(group["success_ci95"].size() == 2);
    CHECK(group["time_to_failure"].contains("mean"));
    CHECK(group["time_to_failure"].contains("median"));
    REQUIRE_FALSE(group["sequence_clusters"].empty());
    for (const char* key : {"signature", "count", "particles"}) CHECK(group["sequence_clusters"][0].contains(key));
  }
  // Group 0 holds particles 0, 2, 4: 0 failed, 2 succeeded, 4 failed numerically.
  CHECK(summary["groups"][0]["outcomes"]["numerical_failure"] == 1);
  CHECK(summary["groups"][0]["success_rate"] == 0.5);
  CHECK(summary["groups"][0]["failure_kinds"] == nlohmann::json{{"roll beyond pi/2", 1}});
  REQUIRE(summary["traces"].size() == 6);
  for (const auto& trace : summary["traces"]) {
    for (const char* key :
         {"index", "group", "params", "outcome", "outcome_detail", "end_time", "event_count", "metrics"}) {
      CHECK_MESSAGE(trace.contains(key), key);
    }
  }
  CHECK(summary["traces"][1]["params"]["link_length[3]"] == 0.1 + 0.2);
  CHECK(summary["traces"][4]["metrics"]["residual"].is_null());  // NaN has no JSON spelling
  CHECK(summary["traces"][0]["event_count"] == 3);
  for (const char* plot : {"telemetry_fan", "survival", "event_raster", "sequence_clusters", "sensitivity"}) {
    CHECK_MESSAGE(fs::exists(scratch.path() / (std::string(plot) + ".gp")), plot);
  }
}

TEST_CASE("a cut-off last line is ignored with a warning, and so are leftover rows of an unfinished trace") {
  ScratchFolder scratch;
  const std::vector<Trace> written = write_folder(scratch.path(), 4);
  // An interrupted fifth append: its telemetry rows went out, half its events row, no record.
  append_text(scratch.path() / "traces.csv", io::detail::telemetry_rows(sample_trace(4)));
  append_text(scratch.path() / "events.csv", "4,0,0.004,beg");
  append_text(scratch.path() / "traces.jsonl", "{\"index\":4,\"group\":0,\"gro");
  const io::LoadedRun loaded = io::load_run(scratch.path());
  REQUIRE(loaded.traces.size() == 4);
  for (const Trace& trace : loaded.traces) check_equal(trace, written[trace.index]);
  REQUIRE(loaded.warnings.size() == 2);
  CHECK(loaded.warnings[0].find("traces.jsonl line 6") != std::string::npos);
  CHECK(loaded.warnings[1].find("ignored 5 rows") != std::string::npos);

  std::ostringstream warnings;
  CHECK(io::load_traces(scratch.path(), warnings).size() == 4);
  CHECK(warnings.str().find("partrace: warning:") != std::string::npos);

  // A row cut off in traces.csv is tolerated the same way.
  append_text(scratch.path() / "traces.csv", "4,0,0.0");
  CHECK(io::load_run(scratch.path()).warnings.size() == 3);
}

TEST_CASE("broken and foreign folders give errors naming the file and the line") {
  ScratchFolder scratch;
  write_folder(scratch.path(), 4);
  const fs::path records = scratch.path() / "traces.jsonl";
  const std::vector<std::string> good = read_lines(records);

  SUBCASE("a malformed middle line of traces.jsonl") {
    std::vector<std::string> broken = good;
    broken[2] = "{\"index\": 1, \"group\": oops}";
    write_lines(records, broken);
    const std::string message = load_error(scratch.path());
    CHECK(message.find("traces.jsonl line 3") != std::string::npos);
  }
  SUBCASE("a record missing a field") {
    std::vector<std::string> broken = good;
    broken[1] = "{\"index\": 0}";
    write_lines(records, broken);
    CHECK(load_error(scratch.path()).find("traces.jsonl line 2: malformed trace record") != std::string::npos);
  }
  SUBCASE("a malformed middle row of traces.csv") {
    const fs::path telemetry = scratch.path() / "traces.csv";
    std::vector<std::string> rows = read_lines(telemetry);
    rows[3] = "0,0,not-a-time,1,2";
    write_lines(telemetry, rows);
    CHECK(load_error(scratch.path()).find("traces.csv line 4") != std::string::npos);
  }
  SUBCASE("a missing file") {
    fs::remove(scratch.path() / "traces.csv");
    CHECK(load_error(scratch.path()).find("missing file " + (scratch.path() / "traces.csv").string()) !=
          std::string::npos);
    fs::remove(scratch.path() / "events.csv");
    fs::remove(records);
    CHECK(load_error(scratch.path()).find("traces.jsonl") != std::string::npos);
    CHECK(load_error(scratch.path() / "nowhere").find("no output folder") != std::string::npos);
  }
  SUBCASE("another format version") {
    std::vector<std::string> foreign = good;
    nlohmann::json header = nlohmann::json::parse(foreign[0]);
    header["format_version"] = 99;
    foreign[0] = header.dump();
    write_lines(records, foreign);
    const std::string message = load_error(scratch.path());
    CHECK(message.find("traces.jsonl line 1") != std::string::npos);
    CHECK(message.find("format version 99") != std::string::npos);
  }
  SUBCASE("not a partrace file at all") {
    write_lines(records, {"name,value", "a,1"});
    CHECK(load_error(scratch.path()).find("traces.jsonl line 1") != std::string::npos);
  }
  SUBCASE("rows and record disagree") {
    const fs::path telemetry = scratch.path() / "traces.csv";
    std::vector<std::string> rows = read_lines(telemetry);
    rows.erase(rows.begin() + 1);
    write_lines(telemetry, rows);
    CHECK(load_error(scratch.path()).find("has 4 telemetry rows, its record promises 5") != std::string::npos);
  }
}

TEST_CASE("an unwritable folder throws naming the path, before anything runs") {
  ScratchFolder scratch;
  const fs::path file = scratch.path() / "a_file";
  std::ofstream(file) << "not a folder";
  const fs::path below_file = file / "results";
  CHECK_THROWS_WITH_AS(io::OutputFolder(below_file, walker_run()), doctest::Contains(below_file.string().c_str()),
                       std::runtime_error);
}

TEST_CASE("resuming keeps the finished traces, drops leftovers, and checks the run") {
  ScratchFolder scratch;
  const std::vector<Trace> written = write_folder(scratch.path(), 3);
  append_text(scratch.path() / "traces.csv", io::detail::telemetry_rows(sample_trace(3)));
  append_text(scratch.path() / "traces.jsonl", "{\"index\":3,");
  {
    io::OutputFolder folder(scratch.path(), walker_run(), io::OpenMode::resume);
    REQUIRE(folder.resumed().size() == 3);
    CHECK_THROWS_AS(folder.append(sample_trace(2)), std::invalid_argument);
    folder.append(sample_trace(3));
    folder.append(sample_trace(5));
  }
  const io::LoadedRun loaded = io::load_run(scratch.path());
  CHECK(loaded.warnings.empty());
  REQUIRE(loaded.traces.size() == 5);
  for (const Trace& trace : loaded.traces) check_equal(trace, sample_trace(trace.index));

  io::RunDescription other = walker_run();
  other.seed = 3;
  CHECK_THROWS_WITH_AS(io::OutputFolder(scratch.path(), other, io::OpenMode::resume), doctest::Contains("seed"),
                       io::FolderInUse);
  io::RunDescription more_particles = walker_run();
  more_particles.configuration["particles"] = 7;
  CHECK_THROWS_WITH_AS(io::OutputFolder(scratch.path(), more_particles, io::OpenMode::resume),
                       doctest::Contains("particles = 6 there, 7 here"), io::FolderInUse);
  io::RunDescription other_option = walker_run();
  other_option.configuration["options"] = {{"--cells", "9"}};
  CHECK_THROWS_WITH_AS(io::OutputFolder(scratch.path(), other_option, io::OpenMode::resume),
                       doctest::Contains("options.--cells = \"9\" here, not set there"), io::FolderInUse);
  io::RunDescription older = walker_run();
  older.partrace_version = "0.0.1";
  CHECK(io::run_difference(older, walker_run()).value_or("").find("partrace version 0.0.1 there") == 0);
  CHECK_FALSE(io::run_difference(walker_run(), walker_run()).has_value());
  // Overwriting starts afresh.
  { io::OutputFolder folder(scratch.path(), other, io::OpenMode::overwrite); }
  CHECK(io::load_run(scratch.path()).traces.empty());
}

TEST_CASE("a new run never touches a folder holding an earlier run's results") {
  ScratchFolder scratch;
  write_folder(scratch.path(), 2);
  std::vector<std::pair<fs::path, std::string>> before;
  for (const auto& entry : fs::directory_iterator(scratch.path())) {
    std::ifstream file(entry.path(), std::ios::binary);
    before.emplace_back(entry.path(), std::string(std::istreambuf_iterator<char>(file), {}));
  }
  CHECK_THROWS_WITH_AS(io::OutputFolder(scratch.path(), walker_run()), doctest::Contains("--overwrite"), io::FolderInUse);
  for (const auto& [path, contents] : before) {
    std::ifstream file(path, std::ios::binary);
    CHECK_MESSAGE(std::string(std::istreambuf_iterator<char>(file), {}) == contents, path.string());
  }
  CHECK(fs::directory_iterator(scratch.path()) != fs::directory_iterator());
}

TEST_CASE("resumed traces keep their wall time, summary.json says whether the run is complete") {
  ScratchFolder scratch;
  {
    io::OutputFolder folder(scratch.path(), walker_run());
    Trace trace = sample_trace(0);
    trace.wall_time = 0.125;
    folder.append(trace);
  }
  io::OutputFolder resumed(scratch.path(), walker_run(), io::OpenMode::resume);
  REQUIRE(resumed.resumed().size() == 1);
  CHECK(resumed.resumed().front().wall_time == 0.125);

  io::RunDescription run = walker_run();
  run.configuration["groups"] = {{{"name", "a"}, {"particles", 5}}, {{"name", "b"}, {"particles", 6}}};
  CHECK(io::expected_particles(run) == 11u);
  run.configuration["shard"] = {{"index", 2}, {"count", 3}};
  CHECK(io::expected_particles(run) == 3u);  // 2, 5, 8 of 0..10
  run.configuration["shard"] = {{"index", 1}, {"count", 3}};
  CHECK(io::expected_particles(run) == 4u);  // 1, 4, 7, 10
  const std::vector<Trace> three = {sample_trace(1), sample_trace(4), sample_trace(7)};
  const auto summary = io::summary_json(run, three, analysis::analyse(three));
  CHECK_FALSE(summary["complete"].get<bool>());
  CHECK(summary["missing_particles"] == 1);
  CHECK_FALSE(io::expected_particles(walker_run()).has_value());
}

TEST_CASE("a picture counts as rendered only when the PNG is whole") {
  ScratchFolder scratch;
  const unsigned char whole[] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n', 0, 0, 0, 0, 'I', 'E', 'N', 'D', 0xae, 0x42, 0x60, 0x82};
  const fs::path good = scratch.path() / "good.png";
  std::ofstream(good, std::ios::binary).write(reinterpret_cast<const char*>(whole), sizeof whole);
  CHECK(io::detail::is_complete_png(good));
  const fs::path cut = scratch.path() / "cut.png";
  std::ofstream(cut, std::ios::binary).write(reinterpret_cast<const char*>(whole), sizeof whole - 3);
  CHECK_FALSE(io::detail::is_complete_png(cut));
  CHECK_FALSE(io::detail::is_complete_png(scratch.path() / "missing.png"));
}

TEST_CASE("append rejects traces that would not read back the same") {
  ScratchFolder scratch;
  io::OutputFolder folder(scratch.path(), walker_run());
  Trace duplicate = sample_trace(0);
  duplicate.parameters.push_back(duplicate.parameters.front());
  CHECK_THROWS_WITH_AS(folder.append(duplicate), doctest::Contains("leg_length"), std::invalid_argument);
  folder.append(sample_trace(1));
  Trace other_channels = sample_trace(2);
  other_channels.telemetry.channel_names = {"yaw", "pitch, deg"};
  CHECK_THROWS_WITH_AS(folder.append(other_channels), doctest::Contains("channels"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(folder.append(sample_trace(1)), doctest::Contains("particle 1 is in"), std::invalid_argument);
  CHECK(io::load_run(scratch.path()).traces.size() == 1);
}

TEST_CASE("plots: scripts and data are written, and render when gnuplot is here") {
  ScratchFolder scratch;
  std::vector<Trace> traces;
  for (std::size_t i = 0; i < 12; ++i) {
    Trace trace = sample_trace(i);
    trace.parameters.push_back({"grid_x", static_cast<double>(i % 4) * 0.01});
    trace.parameters.push_back({"grid_y", static_cast<double>(i / 4) * 0.5});
    traces.push_back(trace);
  }
  io::PlotOptions options;
  options.telemetry_channel = "pitch, deg";
  options.heat_map = io::HeatMapPlot{"grid_x", "grid_y", "upright time (s)", {}};
  options.group_sweep = io::GroupSweepPlot{"gait period (s)", {0.6, 1.5}};
  const io::PlotReport report = io::write_plots(scratch.path(), traces, analysis::analyse(traces), options);
  CHECK(report.scripts.size() == 8);
  // Particles 0, 3, 6 and 9 failed their task: the histogram holds four failures.
  std::ifstream histogram(scratch.path() / "failure_times.dat");
  int failures = 0;
  for (std::string line; std::getline(histogram, line);) {
    if (line.empty() || line.front() == '#') continue;
    failures += std::stoi(line.substr(line.find(' ') + 1));
  }
  CHECK(failures == 4);
  // The sweep's restricted means, by hand from the Kaplan-Meier steps (the numerical failure of
  // particle 4 is censored). Group 0 ends at 0.040 (fails), 0.042, 0.044, 0.046 (fails), 0.048,
  // 0.050 s: S = 5/6 from 0.040 and 5/9 from 0.046, mean 0.040 + 0.006 * 5/6 + 0.004 * 5/9.
  // Group 1 ends at 0.041, 0.043 (fails), 0.045, 0.047, 0.049 (fails), 0.051 s: S = 4/5, then 2/5.
  std::ifstream sweep(scratch.path() / "time_to_failure_sweep.dat");
  std::vector<std::pair<double, double>> means;
  int sweep_failures = 0;
  bool failure_block = false;  // the means come first, then a blank line and the failures
  for (std::string line; std::getline(sweep, line);) {
    if (line.empty()) {
      failure_block = failure_block || !means.empty();
      continue;
    }
    if (line.front() == '#') continue;
    std::istringstream fields(line);
    double setting = 0.0;
    double time = 0.0;
    fields >> setting >> time;
    if (!failure_block) {
      means.emplace_back(setting, time);
    } else {
      ++sweep_failures;
    }
  }
  REQUIRE(means.size() == 2);
  CHECK(means[0].first == 0.6);
  CHECK(means[0].second == doctest::Approx(0.040 + 0.006 * 5.0 / 6.0 + 0.004 * 5.0 / 9.0).epsilon(1e-12));
  CHECK(means[1].first == 1.5);
  CHECK(means[1].second == doctest::Approx(0.043 + 0.006 * 0.8 + 0.002 * 0.4).epsilon(1e-12));
  CHECK(sweep_failures == 4);
  for (const std::string& name : report.scripts) {
    CHECK_MESSAGE(fs::exists(scratch.path() / (name + ".gp")), name);
    CHECK_MESSAGE(fs::exists(scratch.path() / (name + ".dat")), name);
  }
  CHECK(report.rendering.gnuplot_found == io::find_gnuplot().has_value());
  if (report.rendering.gnuplot_found) {
    CHECK(report.rendering.failures.empty());
    CHECK(report.rendering.rendered.size() == report.scripts.size());
  } else {
    CHECK(report.rendering.failures.size() == 1);
  }
  // A channel no trace has is skipped, not an error.
  options.telemetry_channel = "no such channel";
  options.render = false;
  const io::PlotReport skipped = io::write_plots(scratch.path(), traces, analysis::analyse(traces), options);
  CHECK(skipped.skipped.size() == 1);
  // A sweep whose values name no group is skipped too.
  options.telemetry_channel = "roll";
  options.group_sweep = io::GroupSweepPlot{"gait period (s)", {}};
  CHECK(io::write_plots(scratch.path(), traces, analysis::analyse(traces), options).skipped.size() == 1);
}

TEST_CASE("command line: good options parse, each bad one is a usage error naming it") {
  io::CommonOptions defaults;
  defaults.particles = 400;
  defaults.duration = 30.0;
  defaults.out = "results/walker";
  double slope = 0.0702;
  std::string policy = "passive";
  bool record_all = false;
  io::CommandLine command_line("walker", "The passive walker.", defaults);
  command_line.add_option("--slope", "RADIANS", "ramp slope", &slope);
  command_line.add_option("--policy", "NAME", "controller", &policy);
  command_line.add_flag("--record-all", "keep every sample", &record_all);

  SUBCASE("good options") {
    const io::ParseResult result =
        parse(command_line,
              {"--particles", "12", "--threads=3", "--seed", "18446744073709551615", "--duration", "2.5", "--out",
               "/tmp/x", "--quiet", "--shard", "1/4", "--slope", "0.05", "--policy=pd", "--record-all"});
    CHECK(result.status == io::ParseStatus::run);
    CHECK_FALSE(command_line.handle(result).has_value());
    const io::CommonOptions& options = command_line.options();
    CHECK(options.particles == 12);
    CHECK(options.threads == 3);
    CHECK(options.seed == 18446744073709551615ULL);
    CHECK(options.duration == 2.5);
    CHECK(options.out == "/tmp/x");
    CHECK(options.quiet);
    CHECK(options.shard.index == 1);
    CHECK(options.shard.count == 4);
    CHECK(options.shard.owns(5));
    CHECK_FALSE(options.shard.owns(6));
    CHECK(slope == 0.05);
    CHECK(policy == "pd");
    CHECK(record_all);
  }
  SUBCASE("defaults stay when nothing is given, and show in the usage") {
    CHECK(parse(command_line, {}).status == io::ParseStatus::run);
    CHECK(command_line.options().particles == 400);
    const std::string usage = command_line.usage();
    CHECK(usage.find("--particles N") != std::string::npos);
    CHECK(usage.find("(default 400)") != std::string::npos);
    CHECK(usage.find("--slope RADIANS") != std::string::npos);
    CHECK(usage.find("(default 0.0702)") != std::string::npos);
  }
  SUBCASE("help") {
    const io::ParseResult result = parse(command_line, {"--particles", "3", "--help"});
    CHECK(result.status == io::ParseStatus::help);
    std::ostringstream out;
    std::ostringstream errors;
    CHECK(command_line.handle(result, out, errors) == 0);
    CHECK(out.str().find("usage: walker") != std::string::npos);
    CHECK(errors.str().empty());
  }
  SUBCASE("bad options") {
    const std::vector<std::pair<std::vector<const char*>, std::string>> cases = {
        {{"--bogus"}, "--bogus"},
        {{"--particles"}, "--particles"},
        {{"--particles", "abc"}, "--particles"},
        {{"--particles", "0"}, "--particles"},
        {{"--particles", "-5"}, "--particles"},
        {{"--threads", "0"}, "--threads"},
        {{"--threads", "4294967297"}, "--threads"},
        {{"--particles", "5abc"}, "--particles"},
        {{"--particles", "18446744073709551616"}, "--particles"},
        {{"--duration", "1e300"}, "--duration"},
        {{"--duration", "nan"}, "--duration"},
        {{"--seed", "1.5"}, "--seed"},
        {{"--duration", "-1"}, "--duration"},
        {{"--duration", "ten"}, "--duration"},
        {{"--shard", "3/2"}, "--shard"},
        {{"--shard", "a/b"}, "--shard"},
        {{"--shard", "2/2"}, "--shard"},
        {{"--shard", "1"}, "--shard"},
        {{"--slope", "steep"}, "--slope"},
        {{"--quiet=yes"}, "--quiet"},
        {{"stray"}, "stray"},
    };
    for (const auto& bad_case : cases) {
      const std::string& option = bad_case.second;
      const io::ParseResult result = parse(command_line, bad_case.first);
      CHECK_MESSAGE(result.status == io::ParseStatus::usage_error, option);
      CHECK(result.option == option);
      CHECK_MESSAGE(result.message.find(option) != std::string::npos, result.message);
      CHECK(result.exit_status() == 2);
    }
    std::ostringstream out;
    std::ostringstream errors;
    CHECK(command_line.handle(parse(command_line, {"--shard", "3/2"}), out, errors) == 2);
    CHECK(errors.str().find("walker: --shard: expected K/N with 0 <= K < N, got \"3/2\"") != std::string::npos);
    CHECK(errors.str().find("usage: walker") != std::string::npos);
    CHECK(out.str().empty());
  }
  SUBCASE("an experiment cannot take a common option's name") {
    int particles = 0;
    CHECK_THROWS_WITH_AS(command_line.add_option("--particles", "N", "again", &particles),
                         doctest::Contains("--particles"), std::invalid_argument);
    CHECK_THROWS_AS(command_line.add_option("slope", "X", "no dashes", &slope), std::invalid_argument);
  }
  SUBCASE("a binary's own range check") {
    CHECK(parse(command_line, {"--slope", "-0.1"}).status == io::ParseStatus::run);
    const io::ParseResult result = command_line.usage_error("--slope", "--slope must be positive");
    std::ostringstream out;
    std::ostringstream errors;
    CHECK(command_line.handle(result, out, errors) == 2);
    CHECK(errors.str().find("--slope must be positive") != std::string::npos);
  }
}

TEST_CASE("option parser: ranges, positional arguments and the values of every option") {
  io::OptionParser parser("merge", "Merges folders.");
  std::vector<std::string> folders;
  int cells = 4;
  double seconds = 1.0;
  bool overwrite = false;
  parser.set_positionals("OUT SHARD...", "folders", &folders, 2, 3);
  parser.add_option("--cells", "N", "grid cells", &cells, {.min = 1, .max = 1000});
  parser.add_option("--seconds", "S", "time", &seconds, {.min = 0.001});
  parser.add_flag("--overwrite", "replace", &overwrite);
  const auto parse_arguments = [&](std::vector<const char*> arguments) {
    folders.clear();
    arguments.insert(arguments.begin(), "merge");
    return parser.parse(static_cast<int>(arguments.size()), arguments.data());
  };
  CHECK(parse_arguments({"out", "a", "--cells", "12", "b"}).status == io::ParseStatus::run);
  CHECK(folders == std::vector<std::string>{"out", "a", "b"});
  CHECK(cells == 12);
  const auto values = parser.values();
  REQUIRE(values.size() == 3);
  CHECK(values[0] == std::pair<std::string, std::string>{"--cells", "12"});
  CHECK(values[1] == std::pair<std::string, std::string>{"--seconds", "1"});
  CHECK(values[2] == std::pair<std::string, std::string>{"--overwrite", "false"});
  CHECK(parse_arguments({"out"}).message == "expected OUT SHARD...");
  CHECK(parse_arguments({"out", "a", "b", "c"}).message.find("too many arguments") == 0);
  CHECK(parse_arguments({"out", "a", "--cells", "0"}).message == "--cells: expected a value from 1 to 1000, got \"0\"");
  CHECK(parse_arguments({"out", "a", "--cells", "3000000000"}).message.find("--cells: expected an integer from") == 0);
  CHECK(parse_arguments({"out", "a", "--seconds", "0"}).message == "--seconds: expected at least 0.001, got \"0\"");
  CHECK(parse_arguments({"--help"}).exit_status() == 0);
  CHECK(parser.usage().find("usage: merge [options] OUT SHARD...") == 0);
}

TEST_CASE("progress line: counts from several threads, silent when quiet") {
  std::ostringstream quiet_out;
  {
    io::ProgressReporter quiet(10, true, quiet_out);
    quiet.completed(10);
    quiet.finish();
    CHECK(quiet.done() == 10);
  }
  CHECK(quiet_out.str().empty());

  std::ostringstream out;
  io::ProgressReporter progress(40, false, out, 0.0);
  std::vector<std::thread> workers;
  for (int worker = 0; worker < 4; ++worker) {
    workers.emplace_back([&] {
      for (int i = 0; i < 10; ++i) progress.completed();
    });
  }
  for (std::thread& thread : workers) thread.join();
  progress.finish();
  CHECK(progress.done() == 40);
  const std::string text = out.str();
  CHECK(text.find("40/40 particles") != std::string::npos);
  CHECK(text.find("/s") != std::string::npos);
  CHECK(text.back() == '\n');
}

}  // namespace test_io

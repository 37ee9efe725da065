#pragma once
/// \file
/// `Trace`: everything recorded about one particle — its sampled parameters, decimated telemetry,
/// every contact event, its task metrics and how it ended. Traces are what the analysis reads
/// and the report writers write.

#include <partrace/compilation.hpp>
#include <partrace/contact/contact_event.hpp>
#include <partrace/sampling/named_value.hpp>

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace partrace {

/// How a particle's trace ended.
enum class Outcome {
  success,            ///< reached the end (or the task's goal) without failing
  failure,            ///< a failure predicate fired (a fall, a dropped ball, a strike, ...)
  numerical_failure,  ///< the simulation could not go on (non-finite state, contact solver failure, ...)
};

/// The name of an outcome, as written in reports.
constexpr std::string_view to_string(Outcome outcome) {
  switch (outcome) {
    case Outcome::success: return "success";
    case Outcome::failure: return "failure";
    case Outcome::numerical_failure: return "numerical_failure";
  }
  return "unknown";
}

/// A contact event with its shapes and bodies by name, as a trace keeps it.
struct TraceEvent {
  double time = 0.0;                                         ///< s
  contact::ContactEventKind kind = contact::ContactEventKind::begin;
  std::string shape_a;                                       ///< geom name of A
  std::string shape_b;                                       ///< geom name of B
  std::string body_a;                                        ///< body name of A ("world" for the environment)
  std::string body_b;                                        ///< body name of B
  Vector3 point = Vector3::Zero();                           ///< world, m
  Vector3 normal = Vector3::UnitZ();                         ///< world, unit, from A toward B
  double impulse = 0.0;                                      ///< N s

  /// "A/B": the pair as the analysis and reports write it.
  std::string pair() const { return shape_a + "/" + shape_b; }
};

/// Decimated time series of named channels (e.g. base roll, joint angles), sampled together.
struct Telemetry {
  std::vector<std::string> channel_names;  ///< one per channel
  std::vector<double> times;               ///< s, one per sample
  std::vector<double> values;              ///< row-major: sample i, channel j at i * channels + j

  /// Number of channels.
  std::size_t channel_count() const { return channel_names.size(); }
  /// Number of samples.
  std::size_t sample_count() const { return times.size(); }
  /// Value of channel `channel` at sample `sample`.
  double at(std::size_t sample, std::size_t channel) const { return values[sample * channel_count() + channel]; }
  /// Index of the channel called `name`, if there is one.
  std::optional<std::size_t> channel(std::string_view name) const;
};

/// One collision shape as the replay draws it: what it is, its size, the body it is on and its pose
/// on that body.
struct ShapeRecord {
  std::string name;                          ///< geom name
  std::string type;                          ///< "sphere", "box", "cylinder", "capsule", "half_space", "disk_edge", "convex"
  /// m: sphere, disk edge {radius}; box {half x, half y, half z}; cylinder, capsule {radius,
  /// half length}; convex {bounding radius}; half-space {}
  std::vector<double> size;
  int body = -1;                             ///< index into BodyPoses::body_names, -1 for the world (fixed environment)
  Vector3 position = Vector3::Zero();        ///< m: origin of the shape frame in the body frame (world frame if fixed)
  Eigen::Vector4d quaternion{1, 0, 0, 0};    ///< (w, x, y, z): orientation of the shape frame in the body frame
};

/// World poses of every body, at telemetry samples (every ParticleOptions::pose_period) and the
/// end, and the shapes once. Kept in single precision: it is for drawing, and it keeps long traces
/// small.
struct BodyPoses {
  static constexpr std::size_t floats_per_pose = 7;  ///< x, y, z (m, world), then the quaternion w, x, y, z
  std::vector<std::string> body_names;  ///< one per body, in the model's order
  std::vector<int> body_parents;        ///< per body: its parent's index, -1 for the world (the replay draws the links)
  std::vector<ShapeRecord> shapes;      ///< every geom of the world, bodies' and fixed ones
  std::vector<double> times;            ///< s, one per sample
  std::vector<float> values;            ///< sample i, body b at (i * bodies + b) * floats_per_pose

  /// Number of bodies.
  std::size_t body_count() const { return body_names.size(); }
  /// Number of samples.
  std::size_t sample_count() const { return times.size(); }
  /// True when poses were recorded.
  bool empty() const { return times.empty(); }
  /// The 7 floats of body `body` at sample `sample`.
  const float* pose(std::size_t sample, std::size_t body) const {
    return values.data() + (sample * body_count() + body) * floats_per_pose;
  }
};

/// The record of one particle.
struct Trace {
  std::size_t index = 0;                ///< particle index in its ensemble (the random stream's id)
  int group = 0;                        ///< group id (a policy, a plan, a grid cell)
  std::string group_name;               ///< group label, e.g. "step_height=0.03"
  std::vector<NamedValue> parameters;   ///< the sampled (true) parameters, flattened
  Telemetry telemetry;                  ///< decimated channels
  std::vector<TraceEvent> events;       ///< every contact event, in time order
  BodyPoses poses;                      ///< body poses for the replay (empty when not recorded)
  std::vector<NamedValue> metrics;      ///< task-level numbers measured at the end (final ball position, ...)
  std::vector<double> final_state;      ///< [q; v] at the end
  Outcome outcome = Outcome::success;   ///< how it ended
  std::string outcome_detail;           ///< why ("roll beyond pi/2", "contact_solver_failure: ..."), empty on success
  double end_time = 0.0;                ///< s: when it ended (the duration unless terminated early)
  /// Wall-clock seconds the particle took. The one field that differs between identical runs, so
  /// traces.jsonl does not record it (its records stay bit-identical; 0 for traces read back);
  /// summary.json reports it.
  double wall_time = 0.0;

  /// The value of the parameter or metric called `name`, if present.
  std::optional<double> parameter(std::string_view name) const { return find(parameters, name); }
  /// The value of the metric called `name`, if present.
  std::optional<double> metric(std::string_view name) const { return find(metrics, name); }

 private:
  static std::optional<double> find(const std::vector<NamedValue>& values, std::string_view name);
};

}  // namespace partrace

#ifndef PARTRACE_SEPARATE_COMPILATION
#include <partrace/particle/impl/trace.ipp>
#endif

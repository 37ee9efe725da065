#pragma once
/// \file
/// `TimeStepper`: the velocity-level time-stepping complementarity integrator with continuous
/// collision. It models Boost.Odeint's Stepper concept, so `integrate_const` and its observers
/// can drive a World.
///
/// One step of dt is a sequence of mini-steps; each runs the same named stages:
///
///     kinematics -> actuation -> collision -> constraints -> solve -> time of impact -> predicted contacts -> events -> integrate
///
/// - kinematics: poses, twists, mass matrix and its factors, bias and passive forces;
/// - actuation: the system's generalised forces tau at (state, time);
/// - collision: broad phase, then every contact point closer than the margin, plus joint limits
///   near their bounds;
/// - constraints: Jacobian rows and the Delassus operator;
/// - solve: free velocity v* = v + h M^-1 (tau + passive - bias), the velocity-product part of
///   the bias taken at the mid velocity (v + v*) / 2 so that free rotation keeps its energy
///   (multibody/midpoint_velocity.hpp), then the contact solver's impulses give v+ (semi-implicit
///   Euler);
/// - time of impact: conservative advancement along v+ for pairs that are apart; when one would
///   touch before the mini-step ends, the mini-step is cut to that time and solved again, so a
///   step never crosses a first contact (tolerance: ContactSettings::touch_distance, in metres;
///   in time, that distance over the approach speed). A pair resting within ten touch distances
///   whose impact would be plastic is not cut for: it lands on its speculative contact points at
///   the mini-step's end;
/// - predicted contacts: a touching or resting pair whose bodies turn fast enough to bring another feature
///   into contact within the mini-step (its distance along v+ at the end falls below where it
///   started) gets a contact point where it would meet, and the mini-step is solved again;
/// - events: contact begin / end and stick / slip transitions, stamped with the mini-step's
///   start time;
/// - integrate: q advances along v+ on the configuration manifold.

#include <partrace/contact/contact_event.hpp>
#include <partrace/contact/contact_problem.hpp>
#include <partrace/contact/contact_solvers.hpp>
#include <partrace/geometry/broad_phase.hpp>
#include <partrace/geometry/narrow_phase.hpp>
#include <partrace/geometry/time_of_impact.hpp>
#include <partrace/multibody/configuration.hpp>
#include <partrace/multibody/forward_dynamics.hpp>
#include <partrace/multibody/midpoint_velocity.hpp>
#include <partrace/sim/pair_mode_recorder.hpp>
#include <partrace/sim/state.hpp>
#include <partrace/sim/step_status.hpp>
#include <partrace/sim/stepper_statistics.hpp>
#include <partrace/sim/world.hpp>

#include <boost/numeric/odeint/stepper/stepper_categories.hpp>
#include <boost/numeric/odeint/util/unwrap_reference.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace partrace {

/// The time-stepping complementarity integrator for one World; one per particle in flight.
/// Every buffer is sized when it is made, so a step never allocates: the contact capacity is
/// ContactSettings::max_contacts, or the most points the world's geometry can produce when that
/// is fewer (CollisionModel::contact_point_bound; a walker needs a few, not 64). The World must
/// outlive the stepper.
template <contact::ContactSolver Solver = contact::DefaultContactSolver>
class TimeStepper {
 public:
  using state_type = State;            ///< Boost.Odeint: the state
  using deriv_type = State;            ///< Boost.Odeint: unused, required by the concept
  using value_type = double;           ///< Boost.Odeint: scalar type
  using time_type = double;            ///< Boost.Odeint: time type (s)
  using order_type = unsigned short;   ///< Boost.Odeint: order type
  using stepper_category = boost::numeric::odeint::stepper_tag;  ///< a fixed-step stepper

  /// Semi-implicit Euler is first order.
  static constexpr order_type order() { return 1; }

  explicit TimeStepper(const World& world)
      : world_(world),
        data_(world.model()),
        problem_(world.model(), world.settings(),
                 std::max(1, std::min(world.settings().max_contacts, world.collision().contact_point_bound()))),
        solver_(problem_),
        broad_phase_(world.collision()),
        time_of_impact_(world.model()),
        modes_(static_cast<int>(world.collision().candidate_pairs().size()), problem_.row_capacity()),
        geom_poses_(world.collision().geom_count()),
        geom_speed_(world.collision().geom_count(), 0.0),
        twist_(world.model().bodies.size(), Vector6::Zero()),
        pair_distance_(world.collision().candidate_pairs().size(), std::numeric_limits<double>::infinity()),
        pair_approach_(world.collision().candidate_pairs().size(), std::numeric_limits<double>::infinity()),
        tau_(Eigen::VectorXd::Zero(world.model().nv)),
        applied_force_(Eigen::VectorXd::Zero(world.model().nv)),
        free_acceleration_(Eigen::VectorXd::Zero(world.model().nv)),
        free_velocity_(Eigen::VectorXd::Zero(world.model().nv)),
        velocity_next_(Eigen::VectorXd::Zero(world.model().nv)),
        midpoint_piece_start_(Eigen::VectorXd::Zero(world.model().nv)),
        q_next_(Eigen::VectorXd::Zero(world.model().nq)),
        elastic_impulse_(Eigen::VectorXd::Zero(problem_.row_capacity())) {
    touched_pairs_.reserve(world.collision().candidate_pairs().size());
    step_normal_impulse_.assign(static_cast<std::size_t>(world.collision().geom_count()), 0.0);
  }

  /// Advances `x` from time `t` by `dt` seconds under `actuation`. On failure the state is left
  /// at the start of the failing mini-step and the status says why (`failure_detail` more).
  template <Actuation System>
  StepStatus step(System& actuation, State& x, double t, double dt) {
    if (!(std::isfinite(dt) && dt > 0.0)) {
      failure_detail_ = "dt = " + std::to_string(dt) + " s; need a finite dt > 0";
      return StepStatus::invalid_time_step;
    }
    const Model& model = world_.model();
    detail::check_size(x.q, model.nq, "x.q", "TimeStepper::step");
    detail::check_size(x.v, model.nv, "x.v", "TimeStepper::step");
    std::fill(step_normal_impulse_.begin(), step_normal_impulse_.end(), 0.0);
    double time = t;
    double remaining = dt;
    int cuts = 0;
    while (remaining > 1e-12 * dt) {
      double h = remaining;
      const StepStatus status = substep(actuation, x, time, h, cuts < world_.settings().max_substeps);
      if (status != StepStatus::ok) return status;
      if (h < remaining) ++cuts;
      time += h;
      remaining -= h;
    }
    ++statistics_.steps;
    return StepStatus::ok;
  }

  /// Boost.Odeint's entry point: advances `x` by `dt` under `system` (pass it with std::ref when
  /// it must not be copied). Throws StepFailure when the step fails.
  template <typename System>
  void do_step(System system, State& x, double t, double dt) {
    auto& actuation = static_cast<typename boost::numeric::odeint::unwrap_reference<System>::type&>(system);
    const StepStatus status = step(actuation, x, t, dt);
    if (status != StepStatus::ok) throw StepFailure(status, t, failure_detail_);
  }

  const World& world() const { return world_; }                                 ///< the simulated world
  const Data& data() const { return data_; }                                    ///< kinematics of the last mini-step's start
  const contact::ContactProblem& contact_problem() const { return problem_; }   ///< the last mini-step's contacts and impulses

  /// Writes into `impulse` (one entry per geom of the world) each geom's total normal impulse
  /// (N s) over the last `step`, summed over all its mini-steps: divided by that step's length it
  /// is the mean normal force over the step, what the contact-force sensors read. Throws
  /// std::invalid_argument if `impulse` has the wrong size.
  void normal_impulse_per_geom(std::span<double> impulse) const {
    if (impulse.size() != step_normal_impulse_.size()) {
      throw std::invalid_argument("TimeStepper::normal_impulse_per_geom: " + std::to_string(impulse.size()) + " entries for " +
                                  std::to_string(world_.collision().geom_count()) + " geoms");
    }
    std::copy(step_normal_impulse_.begin(), step_normal_impulse_.end(), impulse.begin());
  }
  const StepperStatistics& statistics() const { return statistics_; }           ///< counters
  const std::string& failure_detail() const { return failure_detail_; }         ///< what the last failure was about
  /// The contact mode of candidate pair `pair` after the last mini-step.
  const contact::PairMode& pair_mode(int pair) const { return modes_.mode(pair); }

 private:
  template <typename System>
  StepStatus substep(System& actuation, State& x, double time, double& h, bool allow_cut) {
    if (StepStatus s = kinematics(x); s != StepStatus::ok) return s;
    if (StepStatus s = actuate(actuation, x, time); s != StepStatus::ok) return s;
    if (StepStatus s = collide(x); s != StepStatus::ok) return s;
    problem_.assemble(world_.model(), data_);
    if (!(allow_cut && world_.settings().continuous_collision)) {
      problem_.set_active_contacts(problem_.contact_count());
      if (StepStatus s = solve(x, h); s != StepStatus::ok) return s;
      return integrate_and_record(actuation, x, time, h);
    }
    // Touching contacts first; pairs that are apart are found by the time of impact instead, so
    // that a first contact starts exactly when the shapes meet (and bounces from there).
    problem_.set_active_contacts(touching_contacts_);
    if (StepStatus s = solve(x, h); s != StepStatus::ok) return s;
    const double impact = earliest_impact(x, h);
    const bool cut = impact < h;
    if (cut) {
      h = std::max(impact, std::min(world_.settings().min_substep, h));
      ++statistics_.time_of_impact_cuts;
    }
    if (cut || violates_speculative_contacts(h)) {
      problem_.set_active_contacts(problem_.contact_count());
      if (StepStatus s = solve(x, h); s != StepStatus::ok) return s;
    }
    for (int round = 0; round < max_prediction_rounds && add_predicted_contacts(h, x); ++round) {
      problem_.assemble(world_.model(), data_);
      problem_.set_active_contacts(problem_.contact_count());
      if (StepStatus s = solve(x, h); s != StepStatus::ok) return s;
    }
    return integrate_and_record(actuation, x, time, h);
  }

  // True when `pair` touched in the last mini-step and now rests within resting_gap touch
  // distances with a plastic material: its speculative points join the first solve.
  bool lands_on_speculative_points(int pair) const {
    return modes_.mode(pair).touching && pair_distance_[pair] <= resting_gap * world_.settings().touch_distance &&
           world_.pair_material(pair).restitution == 0.0;
  }

  // True when the velocity found without the speculative contacts would close one of their gaps
  // within h (the time of impact can miss this when a body turns during the step).
  bool violates_speculative_contacts(double h) const {
    if (touching_contacts_ == problem_.contact_count()) return false;
    for (int c = touching_contacts_; c < problem_.contact_count(); ++c) {
      const double normal_velocity = problem_.row_velocity(problem_.normal_row(c), velocity_next_);
      if (problem_.contacts()[c].distance + h * normal_velocity < 0.0) return true;
    }
    return false;
  }

  StepStatus kinematics(const State& x) {
    const Model& model = world_.model();
    if (!x.q.allFinite() || !x.v.allFinite()) return fail(StepStatus::non_finite_state, "the state holds a non-finite value");
    // The sizes were checked by step, the entries just now.
    if (!has_unit_quaternions(model, x.q)) return fail(StepStatus::invalid_state, state_problem(model, x));
    forward_kinematics(model, data_, x.q, x.v);
    mass_matrix(model, data_);
    try {
      factor_mass_matrix(model, data_);
    } catch (const std::runtime_error& error) {
      return fail(StepStatus::non_finite_state, error.what());
    }
    bias_forces(model, data_);
    passive_forces(model, data_);
    return StepStatus::ok;
  }

  template <typename System>
  StepStatus actuate(System& actuation, const State& x, double time) {
    tau_.setZero();
    actuation(x, time, Eigen::Ref<Eigen::VectorXd>(tau_));
    if (!tau_.allFinite()) return fail(StepStatus::non_finite_state, "the actuation returned a non-finite force");
    applied_force_ = tau_ + data_.passive_forces;
    free_acceleration_ = applied_force_ - data_.bias_forces;
    solve_mass_matrix(world_.model(), data_, free_acceleration_);
    free_velocity_step_ = std::numeric_limits<double>::quiet_NaN();
    return StepStatus::ok;
  }

  StepStatus collide(const State& x) {
    const Model& model = world_.model();
    const geometry::CollisionModel& collision = world_.collision();
    const contact::ContactSettings& settings = world_.settings();
    problem_.clear();
    for (const int pair : touched_pairs_) pair_distance_[pair] = std::numeric_limits<double>::infinity();
    touched_pairs_.clear();
    collision.geom_world_poses(data_.X_world, geom_poses_);
    const auto& geoms = collision.geoms();
    for (const geometry::GeomPair& pair : broad_phase_.update(collision, geom_poses_, settings.margin)) {
      geometry::collide(geoms[pair.a].shape, geom_poses_[pair.a], geoms[pair.b].shape, geom_poses_[pair.b], settings.margin, manifold_);
      if (manifold_.empty()) continue;
      const int index = world_.pair_index(pair.a, pair.b);
      const geometry::Material& material = world_.pair_material(index);
      double closest = std::numeric_limits<double>::infinity();
      for (const geometry::ContactPoint& point : manifold_) {
        contact::ContactConstraint constraint;
        constraint.pair = index;
        constraint.body_a = geoms[pair.a].body;
        constraint.body_b = geoms[pair.b].body;
        constraint.position = point.position;
        constraint.normal = point.normal;
        contact::tangent_basis(point.normal, constraint.t1, constraint.t2);
        constraint.distance = point.distance;
        constraint.friction = material.friction;
        constraint.restitution = material.restitution;
        if (!problem_.add_contact(constraint)) {
          return fail(StepStatus::contact_capacity_exceeded,
                      "more than " + std::to_string(problem_.contact_capacity()) + " contact points; raise ContactSettings::max_contacts");
        }
        closest = std::min(closest, point.distance);
      }
      pair_distance_[index] = closest;
      touched_pairs_.push_back(index);
    }
    // Touching contacts first (see substep), with the speculative points of a pair that touched
    // in the last mini-step and rests within resting_gap touch distances without restitution:
    // earliest_impact lets such a pair land on those points rather than cut the step, so leaving
    // them to a second solve (violates_speculative_contacts) would only solve twice.
    touching_contacts_ = 0;
    for (int c = 0; c < problem_.contact_count(); ++c) {
      const contact::ContactConstraint& constraint = problem_.contacts()[c];
      if (constraint.distance <= settings.touch_distance || lands_on_speculative_points(constraint.pair)) {
        problem_.swap_contacts(c, touching_contacts_++);
      }
    }
    for (int dof = 0; dof < model.nv; ++dof) {
      const double position = x.q(model.bodies[model.dof_body[dof]].q_index);
      const double above_lower = position - model.lower_limit(dof);
      const double below_upper = model.upper_limit(dof) - position;
      if (above_lower < settings.margin) problem_.add_limit({dof, 1.0, above_lower});
      if (below_upper < settings.margin) problem_.add_limit({dof, -1.0, below_upper});
    }
    statistics_.most_contacts = std::max(statistics_.most_contacts, problem_.contact_count());
    return StepStatus::ok;
  }

  StepStatus solve(const State& x, double h) {
    // v* depends on the mini-step's start and length only: the solves of one mini-step share it.
    if (h != free_velocity_step_) {
      free_velocity(x, h);
      free_velocity_step_ = h;
    }
    velocity_next_ = free_velocity_;
    if (problem_.row_count() == 0) return StepStatus::ok;
    problem_.set_free_velocity(velocity_next_, h);
    contact::ContactSolveReport report = solver_.solve(problem_);
    ++statistics_.contact_solves;
    count_iterations(report);
    // Restitution must not add energy: where Newton's rule at several simultaneous contacts (a
    // light body squeezed between a heavy one and the ground, a spinning edge) would, the impact
    // is taken as inelastic instead. Should no solver answer the inelastic problem, the elastic
    // answer, which passed its own check, stands: a step is not failed for want of a better one.
    if (report.solved && problem_.restitution_contacts() > 0 && problem_.impulse_work() > 0.0) {
      auto elastic_impulse = elastic_impulse_.head(problem_.row_count());
      elastic_impulse = problem_.impulse();
      problem_.set_free_velocity(velocity_next_, h, false);
      const contact::ContactSolveReport inelastic = solver_.solve(problem_);
      ++statistics_.contact_solves;
      ++statistics_.inelastic_resolves;
      count_iterations(inelastic);
      if (inelastic.solved) {
        report = inelastic;
      } else {
        ++statistics_.elastic_kept;
        problem_.set_free_velocity(velocity_next_, h);
        problem_.impulse() = elastic_impulse;
      }
    }
    if (report.fell_back) ++statistics_.solver_fallbacks;
    if (!report.solved) {
      ++statistics_.solver_failures;
      return fail(StepStatus::contact_solver_failure, "no contact solver answered " + std::to_string(problem_.active_contact_count()) +
                                                          " contacts and " + std::to_string(problem_.limit_count()) +
                                                          " limits: " + report.describe());
    }
    problem_.remember_impulses();
    problem_.apply(world_.model(), data_, velocity_next_);
    return StepStatus::ok;
  }

  void count_iterations(const contact::ContactSolveReport& report) {
    for (int k = 0; k < report.attempt_count; ++k) statistics_.solver_iterations += report.attempts[k].iterations;
  }

  // v* after h without contact: from the explicit step, the velocity-product forces are iterated
  // to the mid velocity once a free body turns by more than midpoint_rotation_per_step in the step
  // (below that the explicit step's energy error is negligible and the sweeps are saved). Where
  // the iteration does not converge (h |omega| beyond about 1, a body spun up by an impact) the
  // step's velocity update is split into up to midpoint_max_pieces midpoint sub-intervals; only
  // if that fails too does the explicit step stand, and it is counted.
  void free_velocity(const State& x, double h) {
    free_velocity_ = x.v + h * free_acceleration_;
    if (!turns_fast(x, h)) return;
    const MidpointSubsteps midpoint = substepped_midpoint_velocity(world_.model(), data_, x.v, applied_force_, h, free_velocity_,
                                                                   midpoint_piece_start_, midpoint_max_pieces, 16, midpoint_tolerance);
    statistics_.midpoint_sweeps += midpoint.iterations;
    if (midpoint.pieces > 1) ++statistics_.midpoint_split;
    if (midpoint.converged) return;
    ++statistics_.midpoint_unconverged;
    free_velocity_ = x.v + h * free_acceleration_;
  }

  // True when some free body turns by more than midpoint_rotation_per_step (rad) within h.
  bool turns_fast(const State& x, double h) const {
    for (const Body& body : world_.model().bodies) {
      if (body.joint_type == JointType::free && h * x.v.segment<3>(body.v_index).norm() > midpoint_rotation_per_step) return true;
    }
    return false;
  }

  // The earliest time of impact within h of a pair that is apart now, moving along v+.
  double earliest_impact(const State& x, double h) {
    const Model& model = world_.model();
    const geometry::CollisionModel& collision = world_.collision();
    const contact::ContactSettings& settings = world_.settings();
    const auto& geoms = collision.geoms();
    double fastest = 0.0;
    detail::body_twists(model, data_, velocity_next_, twist_);
    for (int g = 0; g < collision.geom_count(); ++g) {
      const geometry::GeomPathSpeeds path = geometry::geom_path_speeds(model, data_, geoms[g], geom_poses_[g], velocity_next_);
      const double speed = path.speed;
      geom_speed_[g] = speed > 0.0 && std::isfinite(speed)
                           ? std::min(speed, geometry::geom_motion_speed_bound(geoms[g], twist_[geoms[g].body], path, h))
                           : speed;
      if (std::isfinite(geom_speed_[g])) fastest = std::max(fastest, geom_speed_[g]);
    }
    double earliest = h;
    if (fastest == 0.0) return earliest;
    for (const int pair : touched_pairs_) pair_approach_[pair] = std::numeric_limits<double>::infinity();
    for (int c = 0; c < problem_.contact_count(); ++c) {
      double& approach = pair_approach_[problem_.contacts()[c].pair];
      approach = std::min(approach, problem_.row_velocity(problem_.normal_row(c), velocity_next_));
    }
    for (const geometry::GeomPair& pair : broad_phase_.update(collision, geom_poses_, settings.margin + 2.0 * fastest * h)) {
      const double bound = pair_speed(pair, velocity_next_);
      if (!std::isfinite(bound) || bound == 0.0) continue;
      const int index = world_.pair_index(pair.a, pair.b);
      // A resting pair (contact points within resting_gap touch distances) whose impact would be
      // plastic (no restitution, or closing slower than restitution_threshold) lands on its
      // speculative points at the end of the mini-step instead of cutting it: the chatter of a
      // humanoid's limbs lying on the floor, 10 to 30 um apart, cut each of its steps 6 times.
      // Other features of the pair turning into contact are found by add_predicted_contacts.
      if (pair_distance_[index] <= resting_gap * settings.touch_distance &&
          (world_.pair_material(index).restitution == 0.0 || pair_approach_[index] > -settings.restitution_threshold)) {
        continue;
      }
      double distance = pair_distance_[index];
      if (!std::isfinite(distance)) {
        distance = geometry::signed_distance(geoms[pair.a].shape, geom_poses_[pair.a], geoms[pair.b].shape, geom_poses_[pair.b]).distance;
      }
      if (distance <= settings.touch_distance) continue;
      const auto result = time_of_impact_.advance(model, collision, pair.a, pair.b, distance, bound, x.q, velocity_next_, earliest,
                                                  settings.touch_distance);
      if (result.impact) earliest = std::min(earliest, result.time);
    }
    return earliest;
  }

  // The bound on how fast the distance of `pair` changes along `v` (geometry::pair_speed_bound),
  // from the geoms' speed bounds of the last earliest_impact.
  double pair_speed(const geometry::GeomPair& pair, const Eigen::VectorXd& v) const {
    const auto& geoms = world_.collision().geoms();
    return geometry::pair_speed_bound(world_.model(), data_, geoms[pair.a], geom_poses_[pair.a], geom_speed_[pair.a], geoms[pair.b],
                                      geom_poses_[pair.b], geom_speed_[pair.b], v);
  }

  // A touching pair is held apart only at its contact points, so turning bodies can bring other
  // features of the pair into each other within the mini-step (a tumbling cylinder's far rim into
  // the box it lies on: one contact point, separating, while the pair sinks a centimetre). For
  // each touching or resting pair (within resting_gap touch distances) that can move by more than
  // the margin within h (its speed bound times h),
  // its distance along v+ at the end of the mini-step is checked; where it falls more than
  // deepening_allowance below where it started (or below contact), the witness points found
  // there are carried back, each with its body, to the start of the mini-step and added as a
  // predicted contact point of the pair. Returns true when it added one (the problem must then be assembled and solved
  // again). Pure translation needs no check: the signed distance of convex shapes is convex along
  // a translation, so it never falls below its linearisation at the contact points.
  bool add_predicted_contacts(double h, const State& x) {
    const Model& model = world_.model();
    const geometry::CollisionModel& collision = world_.collision();
    const contact::ContactSettings& settings = world_.settings();
    const auto& geoms = collision.geoms();
    const auto& pairs = collision.candidate_pairs();
    bool added = false;
    for (const int index : touched_pairs_) {
      const double distance = pair_distance_[index];
      const geometry::GeomPair& pair = pairs[index];
      if (distance > resting_gap * settings.touch_distance || !(pair_speed(pair, velocity_next_) * h > settings.margin)) continue;
      const geometry::TimeOfImpact::Placement end = time_of_impact_.placement_at(model, collision, pair.a, pair.b, x.q, velocity_next_, h);
      if (end.distance.distance >= std::min(distance, 0.0) - deepening_allowance * settings.margin) continue;
      const Transform& start_a = geom_poses_[pair.a];
      const Transform& start_b = geom_poses_[pair.b];
      const Vector3 on_a = start_a.apply(end.pose_a.inverse().apply(end.distance.point_on_a));
      const Vector3 on_b = start_b.apply(end.pose_b.inverse().apply(end.distance.point_on_b));
      // The normal turned back with each body; a static geom's stays as it is. Where the two
      // disagree by more than predicted_normal_spread (a body turning by radians within h, as a
      // cylinder spun up to rolling by an impact), the prediction means nothing and is not added.
      const Vector3 with_a = start_a.rotation * (end.pose_a.rotation.transpose() * end.distance.normal);
      const Vector3 with_b = start_b.rotation * (end.pose_b.rotation.transpose() * end.distance.normal);
      const bool static_a = geoms[pair.a].body == world_index;
      const bool static_b = geoms[pair.b].body == world_index;
      if (!static_a && !static_b && with_a.dot(with_b) < std::cos(predicted_normal_spread)) continue;
      const Vector3 turned = static_a ? with_a : (static_b ? with_b : Vector3(with_a + with_b));
      if (!(turned.squaredNorm() > 0.0)) continue;
      contact::ContactConstraint constraint;
      constraint.pair = index;
      constraint.body_a = geoms[pair.a].body;
      constraint.body_b = geoms[pair.b].body;
      constraint.position = 0.5 * (on_a + on_b);
      constraint.normal = turned.normalized();
      contact::tangent_basis(constraint.normal, constraint.t1, constraint.t2);
      // No point of the pair is deeper now than its signed distance says.
      constraint.distance = std::max(constraint.normal.dot(on_b - on_a), std::min(distance, 0.0));
      const geometry::Material& material = world_.pair_material(index);
      constraint.friction = material.friction;
      constraint.restitution = material.restitution;
      if (!problem_.add_contact(constraint)) return added;  // no room: the pair goes on with the points it has
      ++statistics_.predicted_contacts;
      added = true;
    }
    return added;
  }

  template <typename System>
  StepStatus integrate_and_record(System& actuation, State& x, double time, double h) {
    const Model& model = world_.model();
    integrate_configuration(model, x.q, velocity_next_, h, q_next_);
    if (!q_next_.allFinite() || !velocity_next_.allFinite()) {
      return fail(StepStatus::non_finite_state, "the step produced a non-finite state");
    }
    modes_.record(problem_, touched_pairs_, world_.settings(), h);
    const auto& pairs = world_.collision().candidate_pairs();
    const auto& geoms = world_.collision().geoms();
    statistics_.events += modes_.finish_step(
        time,
        [&](int pair, contact::ContactEvent& event) {
          event.geom_a = pairs[pair].a;
          event.geom_b = pairs[pair].b;
          event.body_a = geoms[pairs[pair].a].body;
          event.body_b = geoms[pairs[pair].b].body;
        },
        [&](const contact::ContactEvent& event) {
          if constexpr (requires { actuation.on_contact_event(event); }) actuation.on_contact_event(event);
        });
    x.q = q_next_;
    x.v = velocity_next_;
    const auto impulse = std::as_const(problem_).impulse();
    for (int c = 0; c < problem_.contact_count(); ++c) {
      const double normal_impulse = impulse(problem_.normal_row(c));
      step_normal_impulse_[static_cast<std::size_t>(pairs[problem_.contacts()[c].pair].a)] += normal_impulse;
      step_normal_impulse_[static_cast<std::size_t>(pairs[problem_.contacts()[c].pair].b)] += normal_impulse;
    }
    ++statistics_.substeps;
    return StepStatus::ok;
  }

  StepStatus fail(StepStatus status, std::string detail) {
    failure_detail_ = std::move(detail);
    return status;
  }

  // Rotation in one step (rad) above which the mid-velocity bias forces are iterated: at 1e-3
  // (1 rad/s at 1 ms) the test body of tests/test_robustness.cpp kept its energy to 2e-5 over 10 s.
  static constexpr double midpoint_rotation_per_step = 1e-3;
  // Relative change of v* at which the mid-velocity iteration has converged.
  static constexpr double midpoint_tolerance = 1e-8;
  // Most sub-intervals the mid-velocity update of one mini-step is split into: enough for
  // h |omega| up to about 100 (50,000 rad/s at 2 ms).
  static constexpr int midpoint_max_pieces = 256;
  // Deepening of a touching pair within a mini-step (relative to ContactSettings::margin) above
  // which add_predicted_contacts gives it another contact point.
  static constexpr double deepening_allowance = 0.5;
  // Largest angle (rad) between a predicted contact's normal turned back with either body.
  static constexpr double predicted_normal_spread = 0.5;
  // Distance (in ContactSettings::touch_distance) within which a pair's contact points rest on
  // the other shape: a plastic impact there is not cut for (earliest_impact), and turning features
  // are checked for (add_predicted_contacts).
  static constexpr double resting_gap = 10.0;
  // Rounds of add_predicted_contacts in one mini-step.
  static constexpr int max_prediction_rounds = 2;

  const World& world_;
  Data data_;
  contact::ContactProblem problem_;
  Solver solver_;
  geometry::BroadPhase broad_phase_;
  geometry::ContactManifold manifold_;
  geometry::TimeOfImpact time_of_impact_;
  PairModeRecorder modes_;
  std::vector<Transform> geom_poses_;     // (geoms) X_WG; collide
  std::vector<double> geom_speed_;        // (geoms) speed bounds along v+, m/s; earliest_impact
  std::vector<Vector6> twist_;            // (bodies) body twists along v+, body frame; earliest_impact
  std::vector<double> pair_distance_;     // (candidate pairs) closest contact distance this mini-step, m; collide
  std::vector<int> touched_pairs_;        // pairs with contact points this mini-step; collide
  std::vector<double> pair_approach_;     // (candidate pairs) least normal velocity of the pair's points along v+, m/s; earliest_impact
  std::vector<double> step_normal_impulse_;  // (geoms) normal impulse over the current step's mini-steps, N s
  int touching_contacts_ = 0;             // contacts within the touch distance, ordered first; collide
  Eigen::VectorXd tau_;                   // (nv) actuation; actuate
  Eigen::VectorXd applied_force_;         // (nv) tau + passive; actuate
  Eigen::VectorXd free_acceleration_;     // (nv) M^-1 (tau + passive - bias); actuate
  Eigen::VectorXd free_velocity_;         // (nv) v* of the mini-step, without contact; free_velocity
  double free_velocity_step_ = std::numeric_limits<double>::quiet_NaN();  // the h free_velocity_ is for (NaN: none yet this mini-step); solve
  Eigen::VectorXd velocity_next_;         // (nv) v+ ; solve
  Eigen::VectorXd midpoint_piece_start_;  // (nv) velocity at a mid-velocity sub-interval's start; free_velocity
  Eigen::VectorXd q_next_;                // (nq) configuration after the mini-step; integrate_and_record
  Eigen::VectorXd elastic_impulse_;       // (rows) the elastic answer while an impact is solved again inelastically; solve
  StepperStatistics statistics_;
  std::string failure_detail_;
};

}  // namespace partrace

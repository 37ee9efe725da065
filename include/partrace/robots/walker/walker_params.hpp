#pragma once
/// \file
/// The parameters of the passive dynamic walker (Coleman and Ruina's uncontrolled 3D toy): the
/// fifteen physical parameters the paper perturbs and the contact material, and the walker's time
/// step (one constant: the fixed-point search, `walk` and a walker particle's
/// ParticleOptions::time_step all take it from here).
///
/// Units are nondimensional: lengths in leg lengths (the nominal l is 1), masses in nominal leg
/// masses, time in sqrt(l / g) with g = 1, so gravity has magnitude 1. Inertias are in
/// (nominal leg mass) (leg length)^2 and angles in radians.
///
/// Frames (reference/robots.md). Each leg has a *leg frame* whose origin is the centre of its foot
/// disk: z runs up the leg to the hip hinge at z = l, y is the hinge axis (pointing to the
/// walker's left) and x points forward; the foot disk lies in the leg's x-z plane. The parameters
/// describe the left leg; the right leg is its mirror image (y -> -y), with its disk centre at
/// (0, -w, 0) in the left leg's frame when the legs are parallel. The world is the ramp frame:
/// x downhill, z normal to the ramp, gravity (sin alpha, 0, -cos alpha).

#include <partrace/contact/contact_settings.hpp>
#include <partrace/math/field_check.hpp>
#include <partrace/math/inertia.hpp>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

namespace partrace::robots::walker {

/// Added to each diagonal entry of the leg inertia before it is used (nondimensional inertia).
/// The published tensor is almost a line mass (principal moments 0.19851, 0.19843, 0.000064) and
/// its rounding breaks the triangle inequality by about 1e-5; this padding makes it physical and
/// moves the gait by less than 1e-3 (reference/robots.md).
inline constexpr double inertia_diagonal_padding = 5e-5;

/// The walker's simulation step (units of sqrt(l / g)): about 1000 steps per walking step. The
/// fixed-point search finds the cycle of the walker discretised with this step, so a particle
/// traced with another step would not start on its cycle: a walker particle's
/// ParticleOptions::time_step must be this. Against a step of 2e-4 the nominal fixed point moves
/// by at most 5e-4 rad in angle and 1.1e-3 in rate, the step period by 0.08 % and the stride-map
/// eigenvalue moduli by less than 2e-3, so 1e-3 is kept.
inline constexpr double time_step = 1e-3;

/// Everything that defines one walker, all of it physics (the walker has no controller and no
/// task settings; its time step is `time_step`). The first fifteen members are the paper's parameters,
/// named as in the paper (Coleman and Ruina's symbols); they describe the left leg, and the right
/// leg is its mirror image with mass m2. Both legs use the one inertia tensor, whatever m1 and m2.
///
/// The tensor is within 1e-4 of a line mass, so drawing its six entries independently (5 % each,
/// as the paper does) gives a non-physical tensor for about 95 % of draws; validate() rejects
/// those, naming the inertia fields.
struct Params {
  double Ixx = 0.1982;    ///< leg inertia about its centre of mass, leg frame, xx entry (m l^2)
  double Iyy = 0.0186;    ///< yy entry of the leg inertia (m l^2)
  double Izz = 0.1802;    ///< zz entry of the leg inertia (m l^2)
  double Ixy = 0.0071;    ///< xy entry of the (left) leg's inertia tensor (m l^2); the right leg's is -Ixy
  double Ixz = -0.0023;   ///< xz entry of the leg inertia tensor (m l^2); the same for both legs
  double Iyz = 0.0573;    ///< yz entry of the (left) leg's inertia tensor (m l^2); the right leg's is -Iyz
  double m1 = 1.0;        ///< mass of the left leg (nominal leg masses)
  double alpha = 0.0702;  ///< ramp slope (rad): gravity is tilted by alpha toward the downhill x axis
  double xcm = 0.0;       ///< leg centre of mass, forward of the foot-disk centre (l)
  double ycm = 0.6969;    ///< leg centre of mass, outboard of the foot-disk centre along the hinge axis (l)
  double zcm = 0.1901;    ///< leg centre of mass, above the foot-disk centre along the leg (l)
  double l = 1.0;         ///< leg length: foot-disk centre to hip hinge axis (l)
  double w = 0.3624;      ///< hip width: distance between the two foot-disk planes along the hinge axis (l)
  double r = 0.1236;      ///< foot-disk radius (l)
  double m2 = 1.0;        ///< mass of the right leg (nominal leg masses)

  double friction = 100.0;   ///< Coulomb friction of feet on the ramp (dimensionless); ~100 is no slip
  double restitution = 0.0;  ///< Newton restitution of foot strikes (dimensionless); 0 is plastic
  /// Contact-engine settings (lengths in l, speeds in sqrt(g l), times in sqrt(l / g)).
  contact::ContactSettings contact{};

  /// Throws std::invalid_argument naming the first field out of range: a non-finite value, a
  /// non-positive mass, length or radius, a foot radius not smaller than the leg, a slope not in
  /// (-pi/2, pi/2), an inertia that is not physical after the padding, a material out of range,
  /// or invalid contact settings.
  void validate() const;
};

/// The nominal walker of reference/robots.md (the default member values).
inline Params nominal() { return Params{}; }

/// The rotational inertia of the left leg about its centre of mass in its leg frame (m l^2),
/// with `inertia_diagonal_padding` added to the diagonal.
inline Matrix3 left_leg_inertia(const Params& params) {
  Matrix3 inertia;
  inertia << params.Ixx, params.Ixy, params.Ixz,  //
      params.Ixy, params.Iyy, params.Iyz,         //
      params.Ixz, params.Iyz, params.Izz;
  inertia.diagonal().array() += inertia_diagonal_padding;
  return inertia;
}

/// The rotational inertia of the right leg about its centre of mass in its leg frame (m l^2): the
/// mirror image of the left leg's (the xy and yz entries change sign), padded the same way.
inline Matrix3 right_leg_inertia(const Params& params) {
  const Matrix3 mirror = Vector3(1.0, -1.0, 1.0).asDiagonal();
  return mirror * left_leg_inertia(params) * mirror;
}

/// The left leg's centre of mass in its leg frame (l).
inline Vector3 left_leg_com(const Params& params) { return {params.xcm, params.ycm, params.zcm}; }

/// The right leg's centre of mass in its leg frame (l): the mirror image of the left leg's.
inline Vector3 right_leg_com(const Params& params) { return {params.xcm, -params.ycm, params.zcm}; }

inline void Params::validate() const {
  const FieldCheck check("walker::Params");
  const std::pair<std::string_view, double> every_field[] = {
      {"Ixx", Ixx}, {"Iyy", Iyy}, {"Izz", Izz}, {"Ixy", Ixy}, {"Ixz", Ixz}, {"Iyz", Iyz}, {"m1", m1}, {"alpha", alpha},
      {"xcm", xcm}, {"ycm", ycm}, {"zcm", zcm}, {"l", l},     {"w", w},     {"r", r},     {"m2", m2}, {"friction", friction},
      {"restitution", restitution}};
  for (const auto& [field, value] : every_field) check.finite(field, value);
  const std::pair<std::string_view, double> positive_fields[] = {{"m1", m1}, {"m2", m2}, {"l", l}, {"w", w}, {"r", r},
                                                                 {"Ixx", Ixx}, {"Iyy", Iyy}, {"Izz", Izz}};
  for (const auto& [field, value] : positive_fields) check.positive(field, value);
  check.require(r < l, "r", r, "a foot radius smaller than the leg length l");
  check.require(std::abs(alpha) < 0.5 * std::numbers::pi, "alpha", alpha, "a slope in (-pi/2, pi/2)");
  check.non_negative("friction", friction);
  check.within("restitution", restitution, 0.0, 1.0);
  validate_rotational_inertia(left_leg_inertia(*this),
                              "walker::Params: Ixx, Iyy, Izz, Ixy, Ixz, Iyz (padded by inertia_diagonal_padding)");
  check.nested("contact", contact);
}

}  // namespace partrace::robots::walker

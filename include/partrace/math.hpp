#pragma once
/// \file
/// The math layer: frames, transforms, spatial vectors, inertias, quaternions.

#include <partrace/math/field_check.hpp>
#include <partrace/math/frames.hpp>
#include <partrace/math/inertia.hpp>
#include <partrace/math/quaternion.hpp>
#include <partrace/math/roll_pitch_yaw.hpp>
#include <partrace/math/spatial.hpp>
#include <partrace/math/transform.hpp>

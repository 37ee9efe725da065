#pragma once
/// \file
/// The multibody layer: Model, Data and the algorithms on them.

#include <partrace/multibody/configuration.hpp>
#include <partrace/multibody/data.hpp>
#include <partrace/multibody/energy.hpp>
#include <partrace/multibody/forward_dynamics.hpp>
#include <partrace/multibody/inverse_dynamics.hpp>
#include <partrace/multibody/jacobian.hpp>
#include <partrace/multibody/kinematics.hpp>
#include <partrace/multibody/mass_matrix.hpp>
#include <partrace/multibody/midpoint_velocity.hpp>
#include <partrace/multibody/model.hpp>
#include <partrace/multibody/model_builder.hpp>

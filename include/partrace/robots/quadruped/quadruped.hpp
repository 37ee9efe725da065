#pragma once
/// \file
/// The Links quadruped of the paper: its parameters, model, leg kinematics and gait controller.

#include <partrace/robots/quadruped/gait_controller.hpp>
#include <partrace/robots/quadruped/leg_kinematics.hpp>
#include <partrace/robots/quadruped/links_model.hpp>
#include <partrace/robots/quadruped/links_params.hpp>
#include <partrace/robots/quadruped/links_uncertainty.hpp>

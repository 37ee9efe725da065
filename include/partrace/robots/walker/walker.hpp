#pragma once
/// \file
/// The passive dynamic walker (Coleman and Ruina's 3D toy): parameters, World, gait tracking and
/// the fixed-point search, in one include.

#include <partrace/robots/walker/cycle_prediction.hpp>
#include <partrace/robots/walker/fixed_point.hpp>
#include <partrace/robots/walker/walker_gait.hpp>
#include <partrace/robots/walker/walker_model.hpp>
#include <partrace/robots/walker/walker_params.hpp>
#include <partrace/robots/walker/walker_particle.hpp>

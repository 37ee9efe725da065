#pragma once
/// \file
/// The simulation layer: World, State and the time-stepping integrator.

#include <partrace/sim/free_body.hpp>
#include <partrace/sim/pair_mode_recorder.hpp>
#include <partrace/sim/state.hpp>
#include <partrace/sim/step_status.hpp>
#include <partrace/sim/stepper_statistics.hpp>
#include <partrace/sim/time_stepper.hpp>
#include <partrace/sim/world.hpp>

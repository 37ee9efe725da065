#pragma once
/// \file
/// The particle layer: particles, sensors, control lag, traces and ensembles.

#include <partrace/particle/concepts.hpp>
#include <partrace/particle/control_lag.hpp>
#include <partrace/particle/ensemble.hpp>
#include <partrace/particle/kinematics.hpp>
#include <partrace/particle/particle.hpp>
#include <partrace/particle/sensors.hpp>
#include <partrace/particle/telemetry_channels.hpp>
#include <partrace/particle/trace.hpp>

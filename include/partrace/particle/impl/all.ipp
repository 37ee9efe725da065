#pragma once
/// \file
/// Every definition of the particle layer, for the one translation unit that compiles them (see
/// partrace/compilation.hpp).

#ifndef PARTRACE_SEPARATE_COMPILATION
#error "partrace/particle/impl/all.ipp is for a translation unit built with PARTRACE_SEPARATE_COMPILATION"
#endif

#include <partrace/particle/impl/control_lag.ipp>
#include <partrace/particle/impl/kinematics.ipp>
#include <partrace/particle/impl/particle.ipp>
#include <partrace/particle/impl/pose_recorder.ipp>
#include <partrace/particle/impl/sensors.ipp>
#include <partrace/particle/impl/telemetry_channels.ipp>
#include <partrace/particle/impl/trace.ipp>

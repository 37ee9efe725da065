#pragma once
/// \file
/// Every definition of the multibody layer, for the one translation unit that compiles them (see
/// partrace/compilation.hpp).

#ifndef PARTRACE_SEPARATE_COMPILATION
#error "partrace/multibody/impl/all.ipp is for a translation unit built with PARTRACE_SEPARATE_COMPILATION"
#endif

#include <partrace/multibody/impl/configuration.ipp>
#include <partrace/multibody/impl/energy.ipp>
#include <partrace/multibody/impl/joint.ipp>
#include <partrace/multibody/impl/kinematics.ipp>
#include <partrace/multibody/impl/model.ipp>
#include <partrace/multibody/impl/model_builder.ipp>

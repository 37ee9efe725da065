#pragma once
/// \file
/// Everything partrace offers, in one include.

#include <partrace/version.hpp>

#include <partrace/analysis.hpp>
#include <partrace/contact.hpp>
#include <partrace/geometry.hpp>
#include <partrace/io.hpp>
#include <partrace/math.hpp>
#include <partrace/multibody.hpp>
#include <partrace/particle.hpp>
#include <partrace/sampling.hpp>
#include <partrace/search.hpp>
#include <partrace/sim.hpp>

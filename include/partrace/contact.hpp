#pragma once
/// \file
/// The contact layer: contact problems, friction cones, LCP and contact solvers, contact events.

#include <partrace/contact/contact_event.hpp>
#include <partrace/contact/contact_problem.hpp>
#include <partrace/contact/contact_settings.hpp>
#include <partrace/contact/contact_solve_report.hpp>
#include <partrace/contact/contact_solvers.hpp>
#include <partrace/contact/friction_cone.hpp>
#include <partrace/contact/lcp.hpp>
#include <partrace/contact/lemke.hpp>
#include <partrace/contact/pgs_contact_solver.hpp>

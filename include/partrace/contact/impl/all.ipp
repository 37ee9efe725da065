#pragma once
/// \file
/// Every definition of the contact layer, for the one translation unit that compiles them (see
/// partrace/compilation.hpp).

#ifndef PARTRACE_SEPARATE_COMPILATION
#error "partrace/contact/impl/all.ipp is for a translation unit built with PARTRACE_SEPARATE_COMPILATION"
#endif

#include <partrace/contact/impl/contact_problem.ipp>
#include <partrace/contact/impl/contact_settings.ipp>
#include <partrace/contact/impl/contact_solve_report.ipp>
#include <partrace/contact/impl/contact_solvers.ipp>
#include <partrace/contact/impl/friction_cone.ipp>
#include <partrace/contact/impl/lcp.ipp>
#include <partrace/contact/impl/lemke.ipp>
#include <partrace/contact/impl/pgs_contact_solver.ipp>

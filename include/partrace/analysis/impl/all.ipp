#pragma once
/// \file
/// Every definition of the analysis layer, for the one translation unit that compiles them (see
/// partrace/compilation.hpp).

#ifndef PARTRACE_SEPARATE_COMPILATION
#error "partrace/analysis/impl/all.ipp is for a translation unit built with PARTRACE_SEPARATE_COMPILATION"
#endif

#include <partrace/analysis/impl/analysis_options.ipp>
#include <partrace/analysis/impl/contact_sequence.ipp>
#include <partrace/analysis/impl/group_report.ipp>
#include <partrace/analysis/impl/novel_events.ipp>
#include <partrace/analysis/impl/outcome_outliers.ipp>
#include <partrace/analysis/impl/sensitivity.ipp>
#include <partrace/analysis/impl/sequence_clusters.ipp>
#include <partrace/analysis/impl/statistics.ipp>
#include <partrace/analysis/impl/survival.ipp>
#include <partrace/analysis/impl/task_outcomes.ipp>
#include <partrace/analysis/impl/trace_set.ipp>

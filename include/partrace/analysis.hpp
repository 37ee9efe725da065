#pragma once
/// \file
/// The analysis layer: divergence detection over an ensemble's traces — novel events, novel
/// contact sequences (clustered), novel outcomes to similar events, task-level statistics with
/// confidence intervals and survival curves, and parameter sensitivity.

#include <partrace/analysis/analysis_options.hpp>
#include <partrace/analysis/contact_sequence.hpp>
#include <partrace/analysis/group_report.hpp>
#include <partrace/analysis/novel_events.hpp>
#include <partrace/analysis/outcome_outliers.hpp>
#include <partrace/analysis/sensitivity.hpp>
#include <partrace/analysis/sequence_clusters.hpp>
#include <partrace/analysis/statistics.hpp>
#include <partrace/analysis/survival.hpp>
#include <partrace/analysis/task_outcomes.hpp>
#include <partrace/analysis/trace_set.hpp>

#pragma once
/// \file
/// The io layer: the output folder written as particles finish (traces.jsonl, traces.csv,
/// events.csv), reading it back, summary.json, the standard gnuplot plots, the shared command
/// line of the shipped binaries and their progress line.

#include <partrace/io/command_line.hpp>
#include <partrace/io/experiment.hpp>
#include <partrace/io/folder_format.hpp>
#include <partrace/io/gnuplot.hpp>
#include <partrace/io/html_report.hpp>
#include <partrace/io/load_traces.hpp>
#include <partrace/io/option_parser.hpp>
#include <partrace/io/output_folder.hpp>
#include <partrace/io/plots.hpp>
#include <partrace/io/pose_file.hpp>
#include <partrace/io/progress.hpp>
#include <partrace/io/search_output.hpp>
#include <partrace/io/search_run.hpp>
#include <partrace/io/summary.hpp>

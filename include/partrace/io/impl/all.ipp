#pragma once
/// \file
/// Every definition of the io layer, for the one translation unit that compiles them (see
/// partrace/compilation.hpp).

#ifndef PARTRACE_SEPARATE_COMPILATION
#error "partrace/io/impl/all.ipp is for a translation unit built with PARTRACE_SEPARATE_COMPILATION"
#endif

#include <partrace/io/detail/impl/base64.ipp>
#include <partrace/io/detail/impl/csv_fields.ipp>
#include <partrace/io/detail/impl/exact_numbers.ipp>
#include <partrace/io/detail/impl/line_reader.ipp>
#include <partrace/io/impl/command_line.ipp>
#include <partrace/io/impl/experiment.ipp>
#include <partrace/io/impl/folder_format.ipp>
#include <partrace/io/impl/gnuplot.ipp>
#include <partrace/io/impl/html_report.ipp>
#include <partrace/io/impl/load_traces.ipp>
#include <partrace/io/impl/option_parser.ipp>
#include <partrace/io/impl/output_folder.ipp>
#include <partrace/io/impl/plots.ipp>
#include <partrace/io/impl/pose_file.ipp>
#include <partrace/io/impl/progress.ipp>
#include <partrace/io/impl/search_journal.ipp>
#include <partrace/io/impl/search_output.ipp>
#include <partrace/io/impl/summary.ipp>

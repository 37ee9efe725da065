#pragma once
/// \file
/// CSV fields as RFC 4180 writes them: a field with a comma, quote or line break is quoted and its
/// quotes doubled. Internal to io/; include the io headers instead.

#include <partrace/compilation.hpp>

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace partrace::io::detail {

/// Appends `field` to `out`, quoted when it must be.
PARTRACE_DECL void append_csv_field(std::string& out, std::string_view field);

/// Splits one CSV line (without its line break) into fields, undoing the quoting; nothing when a
/// quote is left open or a quoted field is followed by anything but a comma.
PARTRACE_DECL std::optional<std::vector<std::string>> split_csv_line(std::string_view line);

}  // namespace partrace::io::detail

#ifndef PARTRACE_SEPARATE_COMPILATION
#include <partrace/io/detail/impl/csv_fields.ipp>
#endif

#pragma once
/// \file
/// A trace's contact sequence: the shape pairs of its `begin` events in time order, with chatter
/// folded away, and the edit distance between two sequences.

#include <partrace/compilation.hpp>
#include <partrace/particle/trace.hpp>

#include <algorithm>
#include <cstddef>
#include <limits>
#include <map>
#include <numeric>
#include <string>
#include <vector>

namespace partrace::analysis {

/// Shape pairs ("RF/ground") in the order their contacts began.
using ContactSequence = std::vector<std::string>;

/// The contact sequence of `trace`: the pair of every `begin` event, in time order, except a
/// `begin` that follows the same pair's `end` by at most `chatter_window` (s): that contact merely
/// flickered (chatter) and continues the one before. Only contacts that begin within [`begin`,
/// `end`] (s) enter it, e.g. one step of a walk; by default the whole trace (a contact that ended
/// before `begin` can still make one inside it chatter).
PARTRACE_DECL ContactSequence contact_sequence(const Trace& trace, double chatter_window, double begin = 0.0,
                                               double end = std::numeric_limits<double>::infinity());

namespace detail {

/// min(Levenshtein distance of `a` and `b`, `bound` + 1) for any equality-comparable tokens (pair
/// names, or ids standing for them). Only cells within `bound` of the diagonal can stay within the
/// bound, so only those are computed, and the scan stops once a whole row exceeds it:
/// O(length x bound) rather than O(length^2).
template <typename Token>
std::size_t bounded_edit_distance(const std::vector<Token>& a, const std::vector<Token>& b, std::size_t bound) {
  const std::size_t length_gap = a.size() > b.size() ? a.size() - b.size() : b.size() - a.size();
  const std::size_t beyond = bound + 1;
  if (length_gap > bound) return beyond;
  // Row i holds the distances of a's first i tokens to b's first j; cells never written stay
  // `beyond`, which is what every cell outside the band is.
  std::vector<std::size_t> previous(b.size() + 1, beyond);
  std::vector<std::size_t> current(b.size() + 1, beyond);
  for (std::size_t j = 0; j <= std::min(b.size(), bound); ++j) previous[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    const std::size_t first = i > bound ? i - bound : 0;
    const std::size_t last = std::min(b.size(), i + bound);
    std::size_t row_minimum = beyond;
    if (first == 0) {
      current[0] = i;
      row_minimum = i;
    } else {
      current[first - 1] = beyond;
    }
    for (std::size_t j = std::max<std::size_t>(first, 1); j <= last; ++j) {
      const std::size_t substitution = previous[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      current[j] = std::min({previous[j] + 1, current[j - 1] + 1, substitution, beyond});
      row_minimum = std::min(row_minimum, current[j]);
    }
    if (row_minimum > bound) return beyond;
    std::swap(previous, current);
  }
  return previous[b.size()];
}

}  // namespace detail

/// The Levenshtein distance between `a` and `b` counted in pair tokens: the fewest insertions,
/// deletions and substitutions of whole pairs that turn one into the other.
PARTRACE_DECL std::size_t edit_distance(const ContactSequence& a, const ContactSequence& b);

/// The sequence written as the paper writes it: `{RH/ground, LH/ground, RF/obstacle}`.
PARTRACE_DECL std::string signature_text(const ContactSequence& sequence);

}  // namespace partrace::analysis

#ifndef PARTRACE_SEPARATE_COMPILATION
#include <partrace/analysis/impl/contact_sequence.ipp>
#endif

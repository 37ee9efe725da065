#pragma once
/// \file
/// Definitions of partrace/analysis/contact_sequence.hpp: compiled once with PARTRACE_SEPARATE_COMPILATION, else inline.

#include <partrace/analysis/contact_sequence.hpp>

namespace partrace::analysis {

PARTRACE_DECL ContactSequence contact_sequence(const Trace& trace, double chatter_window, double begin, double end) {
  std::vector<std::size_t> order(trace.events.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return trace.events[a].time < trace.events[b].time; });
  std::map<std::string, double> last_end_time;
  ContactSequence sequence;
  for (std::size_t i : order) {
    const TraceEvent& event = trace.events[i];
    if (event.kind == contact::ContactEventKind::end) {
      last_end_time[event.pair()] = event.time;
    } else if (event.kind == contact::ContactEventKind::begin) {
      std::string pair = event.pair();
      const auto ended = last_end_time.find(pair);
      const bool chatter = ended != last_end_time.end() && event.time - ended->second <= chatter_window;
      if (ended != last_end_time.end()) last_end_time.erase(ended);
      if (!chatter && event.time >= begin && event.time <= end) sequence.push_back(std::move(pair));
    }
  }
  return sequence;
}

PARTRACE_DECL std::size_t edit_distance(const ContactSequence& a, const ContactSequence& b) {
  return detail::bounded_edit_distance(a, b, std::max(a.size(), b.size()));
}

PARTRACE_DECL std::string signature_text(const ContactSequence& sequence) {
  std::string text = "{";
  for (std::size_t i = 0; i < sequence.size(); ++i) {
    if (i > 0) text += ", ";
    text += sequence[i];
  }
  text += "}";
  return text;
}

}  // namespace partrace::analysis

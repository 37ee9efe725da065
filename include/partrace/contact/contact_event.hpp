#pragma once
/// \file
/// Contact events: every mode switch of a pair of shapes (contact begins or ends, sticking turns
/// to sliding and back), and the tracker that detects them step by step.

#include <partrace/math/frames.hpp>

#include <algorithm>
#include <string_view>
#include <vector>

namespace partrace::contact {

/// The kinds of contact mode switch.
enum class ContactEventKind {
  begin,     ///< the pair starts touching
  end,       ///< the pair stops touching
  slip,      ///< a touching pair starts sliding
  stick,     ///< a sliding pair starts sticking
};

/// The name of an event kind, as written in event files.
constexpr std::string_view to_string(ContactEventKind kind) {
  switch (kind) {
    case ContactEventKind::begin: return "begin";
    case ContactEventKind::end: return "end";
    case ContactEventKind::slip: return "slip";
    case ContactEventKind::stick: return "stick";
  }
  return "unknown";
}

/// One mode switch of a pair of shapes. Shape and body indices refer to the World's collision
/// model and Model; `World::describe` turns them into names.
struct ContactEvent {
  double time = 0.0;                  ///< s: start of the (mini-)step in which the new mode holds
  ContactEventKind kind = ContactEventKind::begin;
  int geom_a = -1;                    ///< shape A of the pair
  int geom_b = -1;                    ///< shape B of the pair
  int body_a = -1;                    ///< body of A (-1: world)
  int body_b = -1;                    ///< body of B (-1: world)
  Vector3 point = Vector3::Zero();    ///< world, m: impulse-weighted contact point (deepest point when unloaded)
  Vector3 normal = Vector3::UnitZ();  ///< world, unit, from A toward B
  double impulse = 0.0;               ///< N s: total normal impulse of the pair in that step
};

/// The contact mode of one pair after a step, as the stepper summarises it.
struct PairMode {
  bool touching = false;              ///< some point is within the touch distance or carries load
  bool sliding = false;               ///< some loaded point slides faster than the slip speed
  Vector3 point = Vector3::Zero();    ///< where (world, m)
  Vector3 normal = Vector3::UnitZ();  ///< its normal (world, unit)
  double impulse = 0.0;               ///< total normal impulse (N s)
};

/// Remembers each pair's mode and turns changes into events. Sized once for the number of
/// candidate pairs; never allocates after that. A step costs the pairs reported in it and in the
/// step before, not every candidate pair (a scene of many bodies has tens of thousands).
class ContactEventTracker {
 public:
  /// Tracks `pair_count` pairs, all initially apart.
  explicit ContactEventTracker(int pair_count)
      : previous_(static_cast<std::size_t>(pair_count)), current_(static_cast<std::size_t>(pair_count)), reported_now_(static_cast<std::size_t>(pair_count), 0) {
    reported_.reserve(static_cast<std::size_t>(pair_count));
    reported_before_.reserve(static_cast<std::size_t>(pair_count));
    visited_.reserve(2 * static_cast<std::size_t>(pair_count));
  }

  /// Starts a new step: every pair is assumed apart until `report` says otherwise.
  void begin_step() {
    for (const int pair : reported_) {
      current_[static_cast<std::size_t>(pair)] = PairMode{};
      reported_now_[static_cast<std::size_t>(pair)] = 0;
    }
    reported_.clear();
  }
  /// Records the mode found for `pair` in this step (call for pairs with contact points).
  void report(int pair, const PairMode& mode) {
    current_[static_cast<std::size_t>(pair)] = mode;
    if (reported_now_[static_cast<std::size_t>(pair)] != 0) return;
    reported_now_[static_cast<std::size_t>(pair)] = 1;
    reported_.push_back(pair);
  }

  /// Compares this step's modes with the previous ones and calls `sink(event)` for every change,
  /// in pair order, stamping them with `time`. `describe(pair, event)` fills the shape and body
  /// fields. Returns the number of events.
  template <typename Describe, typename Sink>
  int finish_step(double time, Describe&& describe, Sink&& sink) {
    // Only a pair reported now or in the step before can have changed: the others stay apart.
    visited_.assign(reported_before_.begin(), reported_before_.end());
    visited_.insert(visited_.end(), reported_.begin(), reported_.end());
    std::sort(visited_.begin(), visited_.end());
    visited_.erase(std::unique(visited_.begin(), visited_.end()), visited_.end());
    int count = 0;
    for (const int pair : visited_) {
      const PairMode& before = previous_[static_cast<std::size_t>(pair)];
      const PairMode& now = current_[static_cast<std::size_t>(pair)];
      auto emit = [&](ContactEventKind kind, const PairMode& mode) {
        ContactEvent event;
        event.time = time;
        event.kind = kind;
        event.point = mode.point;
        event.normal = mode.normal;
        event.impulse = mode.impulse;
        describe(pair, event);
        sink(event);
        ++count;
      };
      if (now.touching && !before.touching) {
        emit(ContactEventKind::begin, now);
        if (now.sliding) emit(ContactEventKind::slip, now);
      } else if (!now.touching && before.touching) {
        emit(ContactEventKind::end, before);
      } else if (now.touching && before.touching && now.sliding != before.sliding) {
        emit(now.sliding ? ContactEventKind::slip : ContactEventKind::stick, now);
      }
      previous_[static_cast<std::size_t>(pair)] = now;
    }
    reported_before_.assign(reported_.begin(), reported_.end());
    return count;
  }

  /// The mode of `pair` after the last finished step.
  const PairMode& mode(int pair) const { return previous_[static_cast<std::size_t>(pair)]; }

 private:
  std::vector<PairMode> previous_;
  std::vector<PairMode> current_;
  std::vector<char> reported_now_;     // (pairs) 1 when reported in this step
  std::vector<int> reported_;          // the pairs reported in this step, in the order reported
  std::vector<int> reported_before_;   // those of the last finished step: the only ones whose previous_ mode is not apart
  std::vector<int> visited_;           // finish_step: the two lists merged, ascending
};

}  // namespace partrace::contact

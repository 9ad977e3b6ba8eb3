#include "leash/tracking/leader_tracker.h"

namespace leash::tracking {

const char* toString(TrackState state) {
  switch (state) {
    case TrackState::kSearching:
      return "searching";
    case TrackState::kTentative:
      return "tentative";
    case TrackState::kLocked:
      return "locked";
    case TrackState::kLost:
      return "lost";
  }
  return "searching";
}

LeaderTracker::~LeaderTracker() = default;

const std::vector<AoaBearing>& LeaderTracker::lastBearings() const { return none_; }

}  // namespace leash::tracking

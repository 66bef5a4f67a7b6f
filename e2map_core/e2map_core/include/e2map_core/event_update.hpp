#pragma once
// Event update of an E2Map, Eq. 4-5 of Kim et al., "E2Map: Experience-and-Emotion Map for
// Self-Reflective Robot Navigation with Language Models" (2024).
//
// Rule implemented (per updated cell p_i, sigmas in metres, s = s_emo, T = temperature):
//   v        = unit vector from the centre of p_i to the robot position; (1/sqrt2, 1/sqrt2)
//              if the robot stands on that cell centre
//   g(s)     = ln(s / T)          (weber_fechner)       g(s) = s / T   (linear)
//   f_k      = max(1, |v_k| g(s)) (weber_fechner)       f_k = 1 + |v_k| g(s)  (linear), k in {x, y}
//   sigma_k' = min(sigma_max, max(sigma_k, sigma_k * f_k))
//   w'       = w * N_old(p_i | p_i) / N_new(p_i | p_i) = w * (sigma_x' sigma_y') / (sigma_x sigma_y)
// The paper's literal factor v_k ln(s/T) collapses sigma_k to 0 when v_k = 0 (and shrinks it
// when |v_k| ln(s/T) < 1); the floor of 1 means a Gaussian is never shrunk or collapsed,
// and w' keeps its peak value w N(p_i | p_i) exactly. A widened sigma never exceeds sigma_max
// (a sigma already above it is left as is).
//
// Cells updated: the obstacle-boundary cell nearest the robot (boundary = occupied cell
// with a free 4-neighbour; if the map has no free cell, any non-occupied 4-neighbour;
// restricted to cells of the named object when one is given) and up to n cells on each
// side ALONG the boundary, found by following the 8-connected boundary from that cell in
// its two directions (2n + 1 cells on a long boundary, fewer at the end of an object).
// Each step takes the unvisited boundary neighbour that (1) faces the same free space (shares
// a free 8-neighbour with the current cell, so a thick wall is followed on one face), (2) does
// not touch an earlier cell (no doubling back), (3) is 4-connected, (4) goes straightest,
// (5) has the lowest index. Ties for the nearest cell go to the lowest linear index.

#include <cstdint>
#include <string>
#include <vector>

#include <e2map_core/e2map.hpp>
#include <e2map_core/result.hpp>

namespace e2map
{

/// Outcome of an event update. Anything but kOk means the map was not changed.
enum class UpdateStatus
{
  kOk = 0,
  kInvalidPose,        ///< robot position NaN or infinite
  kOutsideMap,         ///< robot position outside the grid
  kInvalidScore,       ///< score NaN/infinite or outside [score_min, score_max]
  kFactorNotAboveOne,  ///< g(s) <= 1 (weber_fechner: s <= T e) or <= 0 (linear): nothing would widen
  kEmptyMap,           ///< the map has no occupied cell
  kUnknownLabel,       ///< the named object is not among the map's labels (or the map has none)
  kNoBoundaryCell,     ///< no boundary cell (of that object) to update
  kInvalidConfig       ///< the emotion config is not valid
};

/// snake_case name of a status ("ok", "invalid_pose", ...).
const char* toString(UpdateStatus status);

/// An event to apply.
struct EventRequest
{
  double robot_x = 0.0;  ///< robot position at the event, map frame [m]
  double robot_y = 0.0;  ///< [m]
  double score = 0.0;    ///< s_emo = upsetness + guiltiness
  std::string object;    ///< optional label name: only cells of this object ("" = any obstacle)
};

/// What an event update did: code kOk or the reason for refusing, message, and the cells.
struct EventResult : Result<UpdateStatus>
{
  std::vector<int32_t> selected;       ///< linear indices of the selected cells, in boundary order
  std::vector<int32_t> cells;          ///< those whose Gaussian changed (not already at sigma_max), same order
  std::vector<GaussianParams> before;  ///< their Gaussians before the update
  std::vector<GaussianParams> after;   ///< and after
  CellWindow window;                   ///< field cells that were recomputed (empty if none)
  /// Number of cells whose Gaussians were widened (cells.size()).
  uint32_t cellsUpdated() const { return static_cast<uint32_t>(cells.size()); }
};

/// Per-axis widening factor f_k for |v_k| = v_abs (see the rule above).
double widenFactor(WidenRule rule, double score, double temperature, double v_abs);

/// Checks an event without changing anything: code kOk or the reason.
EventResult validateEvent(const E2Map& map, const EventRequest& request);

/// Cells an event at (robot_x, robot_y) [m] would update: nearest boundary cell (of label
/// id `label`, 0 = any) then its neighbours along the boundary, n on each side, in order
/// [side A reversed..., nearest, side B...]. Empty if none.
std::vector<int32_t> selectEventCells(const E2Map& map, double robot_x, double robot_y, uint16_t label, int neighbours);

/// Applies Eq. 4-5 to the selected cells and recomputes the field in the changed window.
/// Refuses (code != kOk, map unchanged) on any bad input listed in UpdateStatus.
EventResult applyEvent(E2Map& map, const EventRequest& request);

}  // namespace e2map

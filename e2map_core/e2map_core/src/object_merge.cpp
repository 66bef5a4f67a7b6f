// The cells of a novel object to merge into an E2Map before an event update (declared in
// event_update.hpp; the merge itself is E2Map::addObject).
#include <e2map_core/event_update.hpp>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace e2map
{
namespace
{
EventResult refuseMerge(UpdateStatus code, const std::string& message)
{
  EventResult r;
  r.code = code;
  r.message = message;
  return r;
}

/// True if some cell of `cells` (sorted) has a 4-neighbour inside the grid that is open once
/// the cells are occupied: free, or, if no free cell would be left, not occupied.
bool bordersOpenSpace(const E2Map& map, const std::vector<int32_t>& cells)
{
  const GridGeometry& g = map.geometry();
  const auto& occ = map.occupancy();
  const auto added = [&](std::size_t i) {
    return std::binary_search(cells.begin(), cells.end(), static_cast<int32_t>(i));
  };
  std::size_t free_left = 0;
  for (std::size_t i = 0; i < occ.size(); ++i)
    if (occ[i] == kFreeCell && !added(i))
      ++free_left;
  constexpr int kD[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
  for (int32_t c : cells)
  {
    int ix = 0, iy = 0;
    g.cellOf(static_cast<std::size_t>(c), ix, iy);
    for (const auto& d : kD)
    {
      if (!g.isInside(ix + d[0], iy + d[1]))
        continue;
      const std::size_t n = g.index(ix + d[0], iy + d[1]);
      const bool open = free_left > 0 ? occ[n] == kFreeCell : occ[n] != kOccupiedCell;
      if (open && !added(n))
        return true;
    }
  }
  return false;
}
}  // namespace

EventResult novelObjectCells(const E2Map& map, const EventRequest& request, std::vector<int32_t>& cells)
{
  cells.clear();
  const GridGeometry& g = map.geometry();
  const std::vector<ObjectPoint>& pts = request.object_points;
  std::ostringstream os;
  if (pts.empty())
  {
    os << "object '" << request.object << "' is not in the map and the request has no object points to merge";
    return refuseMerge(UpdateStatus::kNoObjectPoints, os.str());
  }
  if (pts.size() > request.max_object_points)
  {
    os << pts.size() << " object points, at most " << request.max_object_points << " are accepted";
    return refuseMerge(UpdateStatus::kTooManyObjectPoints, os.str());
  }
  std::size_t outside = 0, on_occupied = 0;
  for (std::size_t k = 0; k < pts.size(); ++k)
  {
    if (!std::isfinite(pts[k].x) || !std::isfinite(pts[k].y))
    {
      os << "object point " << k << " (" << pts[k].x << ", " << pts[k].y << ") is not finite";
      cells.clear();
      return refuseMerge(UpdateStatus::kInvalidObjectPoint, os.str());
    }
    int ix = 0, iy = 0;
    if (!g.worldToCell(pts[k].x, pts[k].y, ix, iy))
      ++outside;
    else if (map.isOccupied(ix, iy))
      ++on_occupied;
    else
      cells.push_back(static_cast<int32_t>(g.index(ix, iy)));
  }
  std::sort(cells.begin(), cells.end());
  cells.erase(std::unique(cells.begin(), cells.end()), cells.end());
  if (outside == pts.size())
  {
    os << "all " << pts.size() << " object points lie outside the map";
    return refuseMerge(UpdateStatus::kObjectOutsideMap, os.str());
  }
  if (cells.empty())
  {
    os << "all " << pts.size() - outside << " object points inside the map lie on occupied cells: nothing new to merge";
    return refuseMerge(UpdateStatus::kNoNewObjectCell, os.str());
  }
  if (!bordersOpenSpace(map, cells))
  {
    os << "none of the " << cells.size() << " cells of object '" << request.object
       << "' borders free space: no boundary cell to update";
    cells.clear();
    return refuseMerge(UpdateStatus::kNoBoundaryCell, os.str());
  }
  EventResult ok;
  os << cells.size() << " new cells from " << pts.size() << " points (" << outside << " outside the map, "
     << on_occupied << " on occupied cells)";
  ok.message = os.str();
  return ok;
}

}  // namespace e2map

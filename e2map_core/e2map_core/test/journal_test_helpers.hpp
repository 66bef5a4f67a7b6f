#pragma once
// Helpers of the journal, store and corpus tests: events applied to a map and persisted.
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <e2map_core/event_update.hpp>
#include <e2map_core/io/map_store.hpp>

namespace e2map
{
namespace test
{

/// The journal record of an applied event.
inline JournalRecord recordOf(const EventRequest& ev, const EventResult& res)
{
  JournalRecord rec;
  rec.stamp = 1.7e9;
  rec.frame = "map";
  rec.x = ev.robot_x;
  rec.y = ev.robot_y;
  rec.score = ev.score;
  rec.object = ev.object;
  rec.cells = res.cells;
  rec.before = res.before;
  rec.after = res.after;
  return rec;
}

/// The k-th test event on sampleMap(): along the wall at y = 0 and at the door (x = 25).
inline EventRequest testEvent(int k)
{
  EventRequest ev;
  ev.robot_x = -1.25 + (3.5 + 4.0 * (k % 8)) * 0.05;
  ev.robot_y = 0.5 + (2.5 + (k % 3)) * 0.05;
  ev.score = 3.0 + (k % 4);
  if (k % 5 == 4)
  {
    ev.robot_x = -1.25 + 22.5 * 0.05;
    ev.robot_y = 0.5 + 14.5 * 0.05;
  }
  return ev;
}

/// Applies test event k to `map` and persists it in `store`.
inline void applyAndPersist(E2Map& map, MapStore& store, int k)
{
  const EventRequest ev = testEvent(k);
  const EventResult res = applyEvent(map, ev);
  ASSERT_TRUE(res.ok()) << res.message;
  const Status r = store.persist(map, recordOf(ev, res));
  ASSERT_TRUE(r.ok()) << r.message;
}

}  // namespace test
}  // namespace e2map

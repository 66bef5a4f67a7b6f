// The indexed heap shared by D* Lite and A*: pop order, key updates both ways, removal from
// the middle, clear, against a plain sorted reference on a fixed-seed operation sequence.
#include <gtest/gtest.h>

#include <map>
#include <random>
#include <utility>

#include "e2map_planner/indexed_heap.hpp"

using e2map::HeapKey;
using e2map::IndexedHeap;

TEST(IndexedHeap, PopsInKeyOrderWithTheSecondKeyBreakingTies)
{
  IndexedHeap heap;
  heap.resize(6);
  heap.push(0, HeapKey{5, 0});
  heap.push(1, HeapKey{3, 2});
  heap.push(2, HeapKey{3, -1});
  heap.push(3, HeapKey{7, 0});
  EXPECT_EQ(heap.size(), 4u);
  EXPECT_TRUE(heap.contains(3));
  EXPECT_FALSE(heap.contains(4));
  heap.update(3, HeapKey{1, 0});  // decrease
  heap.update(2, HeapKey{9, 0});  // increase
  heap.remove(0);
  EXPECT_FALSE(heap.contains(0));
  const int expected[] = {3, 1, 2};
  for (const int v : expected)
  {
    ASSERT_FALSE(heap.empty());
    EXPECT_EQ(heap.top().v, v);
    heap.pop();
    EXPECT_FALSE(heap.contains(v));
  }
  EXPECT_TRUE(heap.empty());
}

TEST(IndexedHeap, MatchesASortedReferenceOnRandomOperations)
{
  const int n = 200;
  IndexedHeap heap;
  heap.resize(n);
  std::map<std::pair<int64_t, int64_t>, int> ref;  // unique keys: (k1, k2 = vertex) -> vertex
  std::map<int, std::pair<int64_t, int64_t>> key_of;
  std::mt19937 rng(7);
  for (int step = 0; step < 5000; ++step)
  {
    const int v = static_cast<int>(rng() % n);
    const std::pair<int64_t, int64_t> k{static_cast<int64_t>(rng() % 50), v};
    const int op = static_cast<int>(rng() % 4);
    if (heap.contains(v))
    {
      ref.erase(key_of[v]);
      if (op == 0)
      {
        heap.remove(v);
        key_of.erase(v);
        continue;
      }
      heap.update(v, HeapKey{k.first, k.second});
    }
    else
    {
      heap.push(v, HeapKey{k.first, k.second});
    }
    ref[k] = v;
    key_of[v] = k;
    if (op == 1 && !ref.empty())
    {
      ASSERT_EQ(heap.top().v, ref.begin()->second) << "step " << step;
      key_of.erase(ref.begin()->second);
      ref.erase(ref.begin());
      heap.pop();
    }
    ASSERT_EQ(heap.size(), ref.size()) << "step " << step;
  }
  heap.clear();
  EXPECT_TRUE(heap.empty());
  for (int v = 0; v < n; ++v)
  {
    EXPECT_FALSE(heap.contains(v));
  }
}

int main(int argc, char** argv)
{
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}

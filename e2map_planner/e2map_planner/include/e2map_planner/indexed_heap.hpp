// Indexed binary min-heap over vertex ids 0..n-1 with a position table, so that a vertex's
// key can be decreased, increased or the vertex removed in O(log n) (the priority queue of
// D* Lite, Koenig & Likhachev 2002, and of the A* reference planner). ROS-free.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace e2map
{
/// Two-part priority, compared lexicographically (D* Lite's [k1; k2]; A* uses [f; -g]).
struct HeapKey
{
  int64_t k1;
  int64_t k2;
};

/// True when `a` comes before `b`.
inline bool keyLess(const HeapKey& a, const HeapKey& b)
{
  return a.k1 < b.k1 || (a.k1 == b.k1 && a.k2 < b.k2);
}

/// Min-heap of (key, vertex) with at most one entry per vertex.
class IndexedHeap
{
public:
  /// One heap entry.
  struct Entry
  {
    HeapKey key;
    int v;
  };

  /// Empties the heap and sizes the position table for vertices 0..n-1.
  void resize(std::size_t n);
  /// Removes every entry (cost: the number of entries, not n).
  void clear();
  /// Inserts `v` (must not be in the heap) with key `k`.
  void push(int v, const HeapKey& k);
  /// Changes the key of `v` (must be in the heap), moving it up or down.
  void update(int v, const HeapKey& k);
  /// Removes `v` (must be in the heap).
  void remove(int v);
  /// Removes the top entry (heap must not be empty).
  void pop() { remove(heap_.front().v); }

  /// True when `v` is in the heap.
  bool contains(int v) const { return pos_[static_cast<std::size_t>(v)] >= 0; }
  /// True when the heap has no entry.
  bool empty() const { return heap_.empty(); }
  /// Number of entries.
  std::size_t size() const { return heap_.size(); }
  /// The entry with the smallest key (heap must not be empty).
  const Entry& top() const { return heap_.front(); }

private:
  void siftUp(std::size_t i);
  void siftDown(std::size_t i);

  std::vector<Entry> heap_;
  std::vector<int> pos_;  // position of each vertex in heap_, or -1
};

}  // namespace e2map

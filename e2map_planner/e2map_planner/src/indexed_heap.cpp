// Indexed binary min-heap (the priority queue of D* Lite and A*).
#include "e2map_planner/indexed_heap.hpp"

namespace e2map
{
void IndexedHeap::resize(std::size_t n)
{
  heap_.clear();
  pos_.assign(n, -1);
}

void IndexedHeap::clear()
{
  for (const Entry& e : heap_)
  {
    pos_[static_cast<std::size_t>(e.v)] = -1;
  }
  heap_.clear();
}

void IndexedHeap::siftUp(std::size_t i)
{
  Entry e = heap_[i];
  while (i > 0)
  {
    const std::size_t parent = (i - 1) / 2;
    if (!keyLess(e.key, heap_[parent].key))
    {
      break;
    }
    heap_[i] = heap_[parent];
    pos_[static_cast<std::size_t>(heap_[i].v)] = static_cast<int>(i);
    i = parent;
  }
  heap_[i] = e;
  pos_[static_cast<std::size_t>(e.v)] = static_cast<int>(i);
}

void IndexedHeap::siftDown(std::size_t i)
{
  const std::size_t n = heap_.size();
  Entry e = heap_[i];
  while (true)
  {
    std::size_t child = 2 * i + 1;
    if (child >= n)
    {
      break;
    }
    if (child + 1 < n && keyLess(heap_[child + 1].key, heap_[child].key))
    {
      ++child;
    }
    if (!keyLess(heap_[child].key, e.key))
    {
      break;
    }
    heap_[i] = heap_[child];
    pos_[static_cast<std::size_t>(heap_[i].v)] = static_cast<int>(i);
    i = child;
  }
  heap_[i] = e;
  pos_[static_cast<std::size_t>(e.v)] = static_cast<int>(i);
}

void IndexedHeap::push(int v, const HeapKey& k)
{
  heap_.push_back(Entry{k, v});
  siftUp(heap_.size() - 1);
}

void IndexedHeap::update(int v, const HeapKey& k)
{
  const std::size_t i = static_cast<std::size_t>(pos_[static_cast<std::size_t>(v)]);
  const bool up = keyLess(k, heap_[i].key);
  heap_[i].key = k;
  if (up)
  {
    siftUp(i);
  }
  else
  {
    siftDown(i);
  }
}

void IndexedHeap::remove(int v)
{
  const std::size_t i = static_cast<std::size_t>(pos_[static_cast<std::size_t>(v)]);
  pos_[static_cast<std::size_t>(v)] = -1;
  const std::size_t last = heap_.size() - 1;
  if (i == last)
  {
    heap_.pop_back();
    return;
  }
  const Entry moved = heap_[last];
  heap_.pop_back();
  heap_[i] = moved;
  pos_[static_cast<std::size_t>(moved.v)] = static_cast<int>(i);
  if (i > 0 && keyLess(moved.key, heap_[(i - 1) / 2].key))
  {
    siftUp(i);
  }
  else
  {
    siftDown(i);
  }
}

}  // namespace e2map

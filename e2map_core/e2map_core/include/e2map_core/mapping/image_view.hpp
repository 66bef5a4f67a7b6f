#pragma once
// A read-only view of a row-major image (depth, ids or a dense feature image).

namespace e2map
{
namespace mapping
{

/// Read-only view of a row-major image with `channels` values per pixel.
template <typename T>
struct ImageView
{
  const T* data = nullptr;  ///< width * height * channels values, row-major
  int width = 0;            ///< columns [px]
  int height = 0;           ///< rows [px]
  int channels = 1;         ///< values per pixel

  /// True if there is no data.
  bool empty() const { return data == nullptr; }
};

}  // namespace mapping
}  // namespace e2map

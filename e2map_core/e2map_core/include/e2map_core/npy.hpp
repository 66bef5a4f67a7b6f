#pragma once
// Minimal reader/writer of NumPy .npy files (format 1.0/2.0 read, 1.0 written; little-endian,
// C order) for the E2Map arrays: float16, float32, int32, uint16, uint8.

#include <cstdint>
#include <string>
#include <vector>

namespace e2map
{

/// Element types supported.
enum class NpyDtype
{
  kFloat16,  ///< "<f2"
  kFloat32,  ///< "<f4"
  kInt32,    ///< "<i4"
  kUint16,   ///< "<u2"
  kUint8     ///< "|u1"
};

/// numpy descr string of a dtype ("<f2", ...).
std::string npyDescr(NpyDtype dtype);
/// Bytes per element.
std::size_t npyItemSize(NpyDtype dtype);

/// Header of a .npy file.
struct NpyHeader
{
  NpyDtype dtype = NpyDtype::kFloat32;
  std::vector<std::size_t> shape;
  std::size_t data_offset = 0;  ///< byte offset of the data in the file
  /// Product of the shape (1 for a 0-d array).
  std::size_t count() const
  {
    std::size_t n = 1;
    for (std::size_t s : shape)
      n *= s;
    return n;
  }
};

/// Reads only the header. "" or a message naming the file and the problem
/// (missing, not a .npy, unsupported dtype or order, truncated).
std::string readNpyHeader(const std::string& path, NpyHeader& header);

/// Reads a whole array of element type T (uint16_t for float16). Checks that the file's
/// dtype is `expected` and that the file holds exactly the data its header announces.
/// "" or a message naming the file and the problem; `out` is resized to count().
template <typename T>
std::string readNpy(const std::string& path, NpyDtype expected, NpyHeader& header, std::vector<T>& out);

/// The bytes writeNpy puts before the data (format 1.0, padded to a multiple of 64).
std::string npyHeaderBytes(NpyDtype dtype, const std::vector<std::size_t>& shape);

/// Writes an array (shape product must equal data size). Plain write + fsync to `path`
/// (callers wanting atomicity write to a tmp name and rename, see map_io.hpp).
/// "" or the reason.
template <typename T>
std::string writeNpy(const std::string& path, NpyDtype dtype, const std::vector<std::size_t>& shape,
                     const std::vector<T>& data);

// Explicit instantiations live in npy.cpp for: uint16_t (f2/u2), float (f4), int32_t (i4), uint8_t (u1).
extern template std::string readNpy<uint16_t>(const std::string&, NpyDtype, NpyHeader&, std::vector<uint16_t>&);
extern template std::string readNpy<float>(const std::string&, NpyDtype, NpyHeader&, std::vector<float>&);
extern template std::string readNpy<int32_t>(const std::string&, NpyDtype, NpyHeader&, std::vector<int32_t>&);
extern template std::string readNpy<uint8_t>(const std::string&, NpyDtype, NpyHeader&, std::vector<uint8_t>&);
extern template std::string writeNpy<uint16_t>(const std::string&, NpyDtype, const std::vector<std::size_t>&,
                                               const std::vector<uint16_t>&);
extern template std::string writeNpy<float>(const std::string&, NpyDtype, const std::vector<std::size_t>&,
                                            const std::vector<float>&);
extern template std::string writeNpy<int32_t>(const std::string&, NpyDtype, const std::vector<std::size_t>&,
                                              const std::vector<int32_t>&);
extern template std::string writeNpy<uint8_t>(const std::string&, NpyDtype, const std::vector<std::size_t>&,
                                              const std::vector<uint8_t>&);

}  // namespace e2map

#include <e2map_core/e2map.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>

namespace e2map
{

uint16_t floatToHalf(float value)
{
  uint32_t f = 0;
  std::memcpy(&f, &value, sizeof(f));
  const uint32_t sign = (f >> 16) & 0x8000u;
  const uint32_t abs = f & 0x7fffffffu;
  if (abs >= 0x7f800000u)  // inf or NaN
    return static_cast<uint16_t>(sign | 0x7c00u | (abs > 0x7f800000u ? (0x200u | ((abs >> 13) & 0x3ffu)) : 0u));
  if (abs >= 0x477ff000u)  // rounds to >= 65520: overflow to inf
    return static_cast<uint16_t>(sign | 0x7c00u);
  if (abs < 0x38800000u)  // below the smallest normal half (2^-14): subnormal or zero
  {
    if (abs < 0x33000000u)  // < 2^-25: rounds to zero
      return static_cast<uint16_t>(sign);
    const uint32_t exp = abs >> 23;
    const uint32_t mant = (abs & 0x7fffffu) | 0x800000u;
    const uint32_t shift = 126u - exp;  // 14 + 113 - exp - 1 ... value = mant * 2^(exp-150), unit 2^-24
    // half subnormal unit is 2^-24: result = mant * 2^(exp - 150 + 24) = mant >> (126 - exp)
    uint32_t result = mant >> shift;
    const uint32_t rem = mant & ((1u << shift) - 1u);
    const uint32_t halfway = 1u << (shift - 1u);
    if (rem > halfway || (rem == halfway && (result & 1u)))
      ++result;
    return static_cast<uint16_t>(sign | result);
  }
  // Normal: rebias exponent (127 -> 15), round mantissa from 23 to 10 bits (nearest even).
  uint32_t result = ((abs >> 13) - ((127u - 15u) << 10));
  const uint32_t rem = abs & 0x1fffu;
  if (rem > 0x1000u || (rem == 0x1000u && (result & 1u)))
    ++result;  // may carry into the exponent, which is still correct
  return static_cast<uint16_t>(sign | result);
}

float halfToFloat(uint16_t bits)
{
  const uint32_t sign = static_cast<uint32_t>(bits & 0x8000u) << 16;
  const uint32_t exp = (bits >> 10) & 0x1fu;
  const uint32_t mant = bits & 0x3ffu;
  uint32_t f = 0;
  if (exp == 0)
  {
    if (mant == 0)
      f = sign;
    else
    {
      // subnormal: normalise
      uint32_t m = mant;
      int e = -1;
      do
      {
        ++e;
        m <<= 1;
      } while ((m & 0x400u) == 0);
      f = sign | (static_cast<uint32_t>(127 - 15 - e) << 23) | ((m & 0x3ffu) << 13);
    }
  }
  else if (exp == 0x1fu)
    f = sign | 0x7f800000u | (mant << 13);
  else
    f = sign | ((exp + 127u - 15u) << 23) | (mant << 13);
  float out = 0.0f;
  std::memcpy(&out, &f, sizeof(out));
  return out;
}

long FeatureLayer::find(std::size_t cell_index) const
{
  return findSortedCell(cells_, cell_index);
}

std::vector<float> FeatureLayer::feature(std::size_t k) const
{
  std::vector<float> out(static_cast<std::size_t>(dim_));
  const uint16_t* row = data_.data() + k * static_cast<std::size_t>(dim_);
  for (int c = 0; c < dim_; ++c)
    out[c] = halfToFloat(row[c]);
  return out;
}

std::string FeatureLayer::set(int dim, std::vector<int32_t> cells, std::vector<uint16_t> data, std::size_t grid_size)
{
  if (dim < 0)
    return "feature dimension must be >= 0 (got " + std::to_string(dim) + ")";
  if (data.size() != cells.size() * static_cast<std::size_t>(dim))
    return "feature data holds " + std::to_string(data.size()) + " values, expected " + std::to_string(cells.size()) +
           " cells x " + std::to_string(dim);
  for (std::size_t k = 0; k < cells.size(); ++k)
  {
    if (cells[k] < 0 || static_cast<std::size_t>(cells[k]) >= grid_size)
      return "feature cell index " + std::to_string(cells[k]) + " (entry " + std::to_string(k) +
             ") outside the grid of " + std::to_string(grid_size) + " cells";
    if (k > 0 && cells[k] <= cells[k - 1])
      return "feature cell indices not sorted strictly ascending at entry " + std::to_string(k);
  }
  dim_ = dim;
  cells_ = std::move(cells);
  data_ = std::move(data);
  return "";
}

std::string FeatureLayer::setFeature(std::size_t cell_index, const std::vector<float>& values, std::size_t grid_size)
{
  if (cell_index >= grid_size)
    return "feature cell index " + std::to_string(cell_index) + " outside the grid";
  if (values.size() != static_cast<std::size_t>(dim_) || dim_ == 0)
    return "feature has " + std::to_string(values.size()) + " values, the layer's dimension is " + std::to_string(dim_);
  const std::size_t d = static_cast<std::size_t>(dim_);
  auto it = std::lower_bound(cells_.begin(), cells_.end(), static_cast<int32_t>(cell_index));
  const std::size_t k = static_cast<std::size_t>(it - cells_.begin());
  if (it == cells_.end() || static_cast<std::size_t>(*it) != cell_index)
  {
    cells_.insert(it, static_cast<int32_t>(cell_index));
    data_.insert(data_.begin() + static_cast<std::ptrdiff_t>(k * d), d, 0);
  }
  for (std::size_t c = 0; c < d; ++c)
    data_[k * d + c] = floatToHalf(values[c]);
  return "";
}

std::string FeatureLayer::setDim(int dim)
{
  if (dim < 0)
    return "feature dimension must be >= 0";
  if (!cells_.empty() && dim != dim_)
    return "cannot change the dimension of a non-empty feature layer";
  dim_ = dim;
  return "";
}

std::string E2Map::create(const GridGeometry& geometry, const std::vector<int8_t>& occupancy,
                          const EmotionConfig& config)
{
  std::string err = geometry.validate();
  if (!err.empty())
    return "grid: " + err;
  if (occupancy.size() != geometry.size())
    return "occupancy has " + std::to_string(occupancy.size()) + " cells, the grid " + std::to_string(geometry.size());
  std::vector<int8_t> occ(occupancy.size());
  std::vector<int32_t> occupied;
  for (std::size_t i = 0; i < occupancy.size(); ++i)
  {
    const int8_t v = occupancy[i];
    occ[i] = v < 0 ? kUnknownCell : (v >= 50 ? kOccupiedCell : kFreeCell);
    if (occ[i] == kOccupiedCell)
      occupied.push_back(static_cast<int32_t>(i));
  }
  EmotionField field;
  err = field.initialize(geometry, occupied, config);
  if (!err.empty())
    return err;
  geometry_ = geometry;
  occupancy_ = std::move(occ);
  features_ = FeatureLayer();
  encoder_.clear();
  labels_.clear();
  label_names_.clear();
  emotion_ = std::move(field);
  return "";
}

uint16_t E2Map::labelId(const std::string& name) const
{
  for (std::size_t k = 0; k < label_names_.size(); ++k)
    if (label_names_[k] == name)
      return static_cast<uint16_t>(k + 1);
  return 0;
}

std::string E2Map::setLabels(std::vector<uint16_t> labels, std::vector<std::string> names)
{
  if (labels.empty() && names.empty())
  {
    labels_.clear();
    label_names_.clear();
    return "";
  }
  if (labels.size() != geometry_.size())
    return "labels have " + std::to_string(labels.size()) + " cells, the grid " + std::to_string(geometry_.size());
  if (names.size() > 65535)
    return "too many label names";
  for (std::size_t i = 0; i < labels.size(); ++i)
    if (labels[i] > names.size())
      return "label id " + std::to_string(labels[i]) + " at cell " + std::to_string(i) + " has no name (" +
             std::to_string(names.size()) + " names)";
  labels_ = std::move(labels);
  label_names_ = std::move(names);
  return "";
}

std::string E2Map::addObject(const std::string& name, const std::vector<int32_t>& cells, CellWindow* recomputed)
{
  if (name.empty())
    return "a new object needs a label name";
  if (labelId(name) != 0)
    return "label '" + name + "' exists already";
  if (label_names_.size() >= 65535)
    return "the map has the most labels a uint16 label layer can hold";
  for (int32_t c : cells)
    if (c < 0 || static_cast<std::size_t>(c) >= occupancy_.size() ||
        occupancy_[static_cast<std::size_t>(c)] == kOccupiedCell)
      return "cell " + std::to_string(c) + " is outside the grid or occupied already";
  const std::string err = emotion_.addCells(cells, recomputed);  // checks duplicates; changes nothing on error
  if (!err.empty())
    return err;
  if (labels_.empty())
    labels_.assign(geometry_.size(), 0);
  label_names_.push_back(name);
  const uint16_t id = static_cast<uint16_t>(label_names_.size());
  for (int32_t c : cells)
  {
    occupancy_[static_cast<std::size_t>(c)] = kOccupiedCell;
    labels_[static_cast<std::size_t>(c)] = id;
  }
  return "";
}

std::string E2Map::setEmotionConfig(const EmotionConfig& config)
{
  EmotionField field;
  std::string err = field.initialize(geometry_, emotion_.cells(), config);
  if (!err.empty())
    return err;
  emotion_ = std::move(field);
  return "";
}

}  // namespace e2map

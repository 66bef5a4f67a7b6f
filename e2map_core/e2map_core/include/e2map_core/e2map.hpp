#pragma once
// The E2Map of Kim et al., "E2Map: Experience-and-Emotion Map for Self-Reflective Robot
// Navigation with Language Models" (2024), Section III-A: a top-down grid with an
// occupancy layer, a language-feature layer (C_lang floats per observed cell, stored as
// float16 for observed cells only), optional object labels, and per-occupied-cell emotion
// parameters Theta_i = {Sigma_i, w_i} with the emotion field they make (emotion_field.hpp).

#include <cstdint>
#include <string>
#include <vector>

#include <e2map_core/emotion_field.hpp>
#include <e2map_core/grid_geometry.hpp>

namespace e2map
{

/// Occupancy values (nav_msgs/OccupancyGrid convention, trinary).
constexpr int8_t kFreeCell = 0;
constexpr int8_t kOccupiedCell = 100;
constexpr int8_t kUnknownCell = -1;

/// float32 -> IEEE binary16 bits (round to nearest even; overflow -> inf; NaN kept).
uint16_t floatToHalf(float value);
/// IEEE binary16 bits -> float32 (exact, subnormals included).
float halfToFloat(uint16_t bits);

/// Language features of the observed cells: row k (dim() float16 values) belongs to
/// cell cells()[k]; cells sorted strictly ascending. Memory = M * C * 2 bytes + M * 4.
class FeatureLayer
{
public:
  FeatureLayer() = default;
  /// Feature dimension C (0 = no features).
  int dim() const { return dim_; }
  /// Number of observed cells M.
  std::size_t count() const { return cells_.size(); }
  /// Sorted linear indices of the observed cells.
  const std::vector<int32_t>& cells() const { return cells_; }
  /// Raw float16 bits, row-major [M, C].
  const std::vector<uint16_t>& halfData() const { return data_; }
  /// Position of a cell in cells(), or -1 if it was not observed.
  long find(std::size_t cell_index) const;
  /// Feature of the k-th observed cell converted to float32 (size dim()).
  std::vector<float> feature(std::size_t k) const;
  /// Replaces the layer. cells sorted strictly ascending and < grid_size, data.size() ==
  /// cells.size() * dim. Returns "" or the reason; on error nothing changes.
  /// The vectors are moved in (no copy of the feature block).
  std::string set(int dim, std::vector<int32_t> cells, std::vector<uint16_t> data, std::size_t grid_size);
  /// Sets one observed cell's feature from float32 values (inserting the cell if new;
  /// appending in index order is O(1), inserting in the middle O(M*C)).
  std::string setFeature(std::size_t cell_index, const std::vector<float>& values, std::size_t grid_size);
  /// Drops all features (dim stays).
  void clear()
  {
    cells_.clear();
    data_.clear();
  }
  /// Sets the dimension of an empty layer; "" or the reason.
  std::string setDim(int dim);
  /// Bytes held by the feature block and the cell index (capacity, i.e. real allocation).
  std::size_t bytesAllocated() const
  {
    return data_.capacity() * sizeof(uint16_t) + cells_.capacity() * sizeof(int32_t);
  }

private:
  int dim_ = 0;
  std::vector<int32_t> cells_;
  std::vector<uint16_t> data_;
};

/// A whole E2Map: geometry, occupancy, features, labels, emotion.
class E2Map
{
public:
  E2Map() = default;

  /// Makes a map from an occupancy grid (row-major, values kFreeCell / kOccupiedCell /
  /// kUnknownCell; any value >= 50 counts as occupied, < 0 as unknown, else free) and
  /// initialises the emotion of every occupied cell (sigma0, w = 1 / N_val). No features,
  /// no labels. Returns "" or the reason; on error the map is unchanged.
  std::string create(const GridGeometry& geometry, const std::vector<int8_t>& occupancy, const EmotionConfig& config);

  /// Grid geometry.
  const GridGeometry& geometry() const { return geometry_; }
  /// Map frame id ("map" by default).
  const std::string& frameId() const { return frame_id_; }
  void setFrameId(const std::string& frame_id) { frame_id_ = frame_id; }

  /// Occupancy (row-major, kFreeCell / kOccupiedCell / kUnknownCell).
  const std::vector<int8_t>& occupancy() const { return occupancy_; }
  /// True if cell (ix, iy) is inside and occupied.
  bool isOccupied(int ix, int iy) const
  {
    return geometry_.isInside(ix, iy) && occupancy_[geometry_.index(ix, iy)] == kOccupiedCell;
  }
  /// Number of occupied cells (= number of emotion Gaussians).
  std::size_t occupiedCount() const { return emotion_.count(); }

  /// Language features (C_lang per observed cell, float16).
  const FeatureLayer& features() const { return features_; }
  FeatureLayer& features() { return features_; }
  /// Name of the encoder of the features ("" if none).
  const std::string& encoder() const { return encoder_; }
  void setEncoder(const std::string& encoder) { encoder_ = encoder; }

  /// Object label per cell (row-major uint16, 0 = none, k = labelNames()[k-1]); empty if the map has none.
  const std::vector<uint16_t>& labels() const { return labels_; }
  /// Names of the labels.
  const std::vector<std::string>& labelNames() const { return label_names_; }
  /// Label id (1-based) of a name, or 0 if unknown.
  uint16_t labelId(const std::string& name) const;
  /// Sets the labels (size == geometry().size() and every id <= names.size(), or both
  /// empty to drop them). Returns "" or the reason; on error nothing changes.
  std::string setLabels(std::vector<uint16_t> labels, std::vector<std::string> names);

  /// Adds a new object: the given cells (linear indices inside the grid, not occupied, no
  /// duplicates) become occupied with a new label id named `name` (a name not yet among the
  /// labels; a map without labels gets a label layer), with emotion Gaussians as
  /// EmotionField::addCells makes them. `recomputed` (if given) receives the recomputed field
  /// window. Returns "" or the reason; on error nothing changes.
  std::string addObject(const std::string& name, const std::vector<int32_t>& cells, CellWindow* recomputed = nullptr);

  /// Emotion Gaussians and field.
  const EmotionField& emotion() const { return emotion_; }
  EmotionField& emotion() { return emotion_; }
  /// Emotion parameters the map was built with (== emotion().config()).
  const EmotionConfig& emotionConfig() const { return emotion_.config(); }
  /// Re-initialises the emotion of all occupied cells with a new config (e.g. ROS parameters).
  std::string setEmotionConfig(const EmotionConfig& config);

private:
  friend class MapIoAccess;  // io/e2map_directory.cpp fills maps without re-initialising the emotion
  GridGeometry geometry_;
  std::string frame_id_ = "map";
  std::vector<int8_t> occupancy_;
  FeatureLayer features_;
  std::string encoder_;
  std::vector<uint16_t> labels_;
  std::vector<std::string> label_names_;
  EmotionField emotion_;
};

}  // namespace e2map

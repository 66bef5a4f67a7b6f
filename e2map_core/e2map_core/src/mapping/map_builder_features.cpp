// Per-cell features of the map builder: a running, view-weighted mean of the pixel features
// of the (raw, strided) points that fall into each grid cell.
#include <e2map_core/mapping/map_builder.hpp>

#include <algorithm>
#include <cmath>

namespace e2map
{
namespace mapping
{
namespace
{

/// Weight of a point at `depth`: depth^-power (1/depth^2 without pow for the default).
float depthWeight(float depth, double power)
{
  if (power == 0.0)
    return 1.0f;
  if (power == 2.0)
    return 1.0f / (depth * depth);
  return static_cast<float>(std::pow(static_cast<double>(depth), -power));
}

bool allFinite(const float* v, int n)
{
  for (int i = 0; i < n; ++i)
    if (!std::isfinite(v[i]))
      return false;
  return true;
}

}  // namespace

void MapBuilder::collectSamples(const Frame& f, const std::vector<float>& xyz, const std::vector<int32_t>& pixels,
                                const std::vector<float>& depths, std::vector<FeatureSample>& samples,
                                IntegrateStats& st)
{
  const bool ids_mode = !f.ids.empty();
  const bool dense_mode = !f.features.empty();
  std::vector<int8_t> finite;  // dense mode: per feature pixel, -1 unknown, 0 no, 1 yes
  if (dense_mode)
    finite.assign(static_cast<std::size_t>(f.features.width) * f.features.height, -1);
  samples.reserve(pixels.size());
  const uint32_t stamp = static_cast<uint32_t>(frames_);
  for (std::size_t i = 0; i < pixels.size(); ++i)
  {
    int ix = 0, iy = 0;
    if (!geometry_.worldToCell(xyz[3 * i], xyz[3 * i + 1], ix, iy))
    {
      ++st.outside_map;
      continue;
    }
    const uint32_t cell = static_cast<uint32_t>(geometry_.index(ix, iy));
    if (cell_stamp_[cell] != stamp)
    {
      cell_stamp_[cell] = stamp;
      ++st.cells_updated;
    }
    uint32_t source = 0;
    if (ids_mode)
    {
      source = f.ids.data[pixels[i]];
      if (source == 0)
        continue;
    }
    else if (dense_mode)
    {
      const int u = pixels[i] % f.depth.width, v = pixels[i] / f.depth.width;
      const int fu = std::min(f.features.width - 1, (2 * u + 1) * f.features.width / (2 * f.depth.width));
      const int fv = std::min(f.features.height - 1, (2 * v + 1) * f.features.height / (2 * f.depth.height));
      source = static_cast<uint32_t>(fv * f.features.width + fu);
      if (finite[source] < 0)
        finite[source] = allFinite(f.features.data + static_cast<std::size_t>(source) * feature_dim_, feature_dim_);
      if (finite[source] == 0)
        continue;
    }
    else
      continue;
    ++st.feature_points;
    samples.push_back(
        {(static_cast<uint64_t>(cell) << 32) | source, depthWeight(depths[i], config_.feature_depth_power)});
  }
}

int32_t MapBuilder::rowOf(int32_t cell)
{
  int32_t& row = cell_row_[static_cast<std::size_t>(cell)];
  if (row < 0)
  {
    row = static_cast<int32_t>(row_cell_.size());
    row_cell_.push_back(cell);
    feature_sum_.resize(feature_sum_.size() + static_cast<std::size_t>(feature_dim_), 0.0f);
    row_weight_.push_back(0.0);
    id_weight_.emplace_back();
  }
  return row;
}

void MapBuilder::accumulate(const Frame& f, std::vector<FeatureSample>& samples)
{
  // Merge samples of the same (cell, source) first: each feature vector is added once per cell.
  std::sort(samples.begin(), samples.end(),
            [](const FeatureSample& a, const FeatureSample& b) { return a.key < b.key; });
  const bool ids_mode = !f.ids.empty();
  const float* base = ids_mode ? f.table.data : f.features.data;
  for (std::size_t i = 0; i < samples.size();)
  {
    const uint64_t key = samples[i].key;
    double w = 0.0;
    for (; i < samples.size() && samples[i].key == key; ++i)
      w += samples[i].weight;
    const int32_t row = rowOf(static_cast<int32_t>(key >> 32));
    const uint32_t source = static_cast<uint32_t>(key & 0xffffffffu);
    const float* feat = base + static_cast<std::size_t>(source) * feature_dim_;
    float* sum = feature_sum_.data() + static_cast<std::size_t>(row) * feature_dim_;
    const float wf = static_cast<float>(w);
    for (int d = 0; d < feature_dim_; ++d)
      sum[d] += wf * feat[d];
    row_weight_[row] += w;
    if (!ids_mode)
      continue;
    auto& ids = id_weight_[row];
    auto it = std::find_if(ids.begin(), ids.end(), [&](const auto& p) { return p.first == source; });
    if (it == ids.end())
      ids.emplace_back(static_cast<uint16_t>(source), wf);
    else
      it->second += wf;
  }
}

std::pair<std::vector<int32_t>, std::vector<float>> MapBuilder::features() const
{
  std::pair<std::vector<int32_t>, std::vector<float>> out;
  for (std::size_t cell = 0; cell < cell_row_.size(); ++cell)
  {
    const int32_t row = cell_row_[cell];
    if (row < 0 || !(row_weight_[row] > 0.0))
      continue;
    out.first.push_back(static_cast<int32_t>(cell));
    const float* sum = feature_sum_.data() + static_cast<std::size_t>(row) * feature_dim_;
    const double inv = 1.0 / row_weight_[row];
    for (int d = 0; d < feature_dim_; ++d)
      out.second.push_back(static_cast<float>(sum[d] * inv));
  }
  return out;
}

std::vector<uint16_t> MapBuilder::labelIds() const
{
  std::vector<uint16_t> labels(cell_row_.size(), 0);
  for (std::size_t cell = 0; cell < cell_row_.size(); ++cell)
  {
    const int32_t row = cell_row_[cell];
    if (row < 0)
      continue;
    float best = 0.0f;
    for (const auto& p : id_weight_[row])
      if (p.second > best || (p.second == best && best > 0.0f && p.first < labels[cell]))
      {
        best = p.second;
        labels[cell] = p.first;
      }
  }
  return labels;
}

}  // namespace mapping
}  // namespace e2map

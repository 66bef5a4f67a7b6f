// Saving E2Map directories (doc/e2map_format.md): every file is staged under a unique
// temporary name, fsynced, then all are renamed, the header last.
#include <e2map_core/io/e2map_directory.hpp>

#include <cstdio>
#include <sstream>
#include <utility>
#include <vector>

#include <e2map_core/io/map_server_yaml.hpp>
#include <e2map_core/npy.hpp>

#include "io/fs.hpp"
#include "io/yaml_fields.hpp"

namespace e2map
{
namespace
{
/// Files of one save: each written to its own temporary file; commit() renames them in the
/// order they were added. Temporary files not committed are removed on destruction.
class StagedFiles
{
public:
  explicit StagedFiles(std::string dir) : dir_(std::move(dir)) {}
  StagedFiles(const StagedFiles&) = delete;
  StagedFiles& operator=(const StagedFiles&) = delete;
  ~StagedFiles()
  {
    for (const auto& f : files_)
      std::remove(f.second.c_str());
  }

  /// Stages `bytes` as file `name` of the directory.
  Status addBytes(const std::string& name, const std::string& bytes)
  {
    std::string tmp;
    Status r = stage(name, tmp);
    if (r.ok())
      r = io::writeSynced(tmp, bytes);
    return r;
  }

  /// Stages a .npy array as file `name`.
  template <typename T>
  Status addNpy(const std::string& name, NpyDtype dtype, const std::vector<std::size_t>& shape,
                const std::vector<T>& data)
  {
    std::string tmp;
    Status r = stage(name, tmp);
    if (!r.ok())
      return r;
    const std::string err = writeNpy(tmp, dtype, shape, data);
    return err.empty() ? Status::success() : Status::failure(ErrorCode::kIoError, err);
  }

  /// Renames every staged file into place, in order; stops at the first failure.
  Status commit()
  {
    while (!files_.empty())
    {
      const auto f = files_.front();
      files_.erase(files_.begin());
      const Status r = io::renameInto(f.second, f.first);
      if (!r.ok())
        return r;
    }
    io::syncDir(dir_);
    return Status::success();
  }

private:
  Status stage(const std::string& name, std::string& tmp)
  {
    const std::string path = io::joinPath(dir_, name);
    Status r = io::createTemporary(path, tmp);
    if (r.ok())
      files_.emplace_back(path, tmp);
    return r;
  }

  std::string dir_;
  std::vector<std::pair<std::string, std::string>> files_;  ///< (final path, temporary path)
};

/// The e2map.yaml text of a map.
std::string headerText(const E2Map& map)
{
  const GridGeometry& g = map.geometry();
  const EmotionConfig& c = map.emotionConfig();
  std::ostringstream os;
  os << "format: e2map\nversion: 1\n"
     << "frame_id: " << io::yamlString(map.frameId()) << "\n"
     << "resolution: " << io::yamlDouble(g.resolution()) << "\n"
     << "origin: [" << io::yamlDouble(g.originX()) << ", " << io::yamlDouble(g.originY()) << ", 0.0]\n"
     << "width: " << g.width() << "\nheight: " << g.height() << "\n"
     << "feature_dim: " << map.features().dim() << "\n"
     << "encoder: " << io::yamlString(map.encoder()) << "\n"
     << "label_names: [";
  for (std::size_t k = 0; k < map.labelNames().size(); ++k)
    os << (k ? ", " : "") << io::yamlString(map.labelNames()[k]);
  os << "]\n"
     << "emotion:\n"
     << "  sigma0: " << io::yamlDouble(c.sigma0) << "\n"
     << "  threshold: " << io::yamlDouble(c.threshold) << "\n"
     << "  temperature: " << io::yamlDouble(c.temperature) << "\n"
     << "  sigma_max: " << io::yamlDouble(c.sigma_max) << "\n"
     << "  rule: " << widenRuleName(c.rule) << "\n"
     << "  neighbours: " << c.neighbours << "\n"
     << "  score_min: " << io::yamlDouble(c.score_min) << "\n"
     << "  score_max: " << io::yamlDouble(c.score_max) << "\n";
  return os.str();
}

/// occupancy.pgm + occupancy.yaml.
Status stageOccupancy(const E2Map& map, StagedFiles& files)
{
  std::string pgm;
  Status r = encodeMapImage("occupancy.pgm", occupancyImage(map.geometry(), map.occupancy()), pgm);
  if (r.ok())
    r = files.addBytes("occupancy.pgm", pgm);
  if (r.ok())
    r = files.addBytes("occupancy.yaml", mapServerYamlText("occupancy.pgm", map.geometry()));
  return r;
}

/// emotion_cells.npy + emotion.npy.
Status stageEmotion(const EmotionField& em, StagedFiles& files)
{
  const std::size_t n = em.count();
  std::vector<float> raw(3 * n);
  for (std::size_t k = 0; k < n; ++k)
  {
    raw[3 * k] = em.gaussian(k).sigma_x;
    raw[3 * k + 1] = em.gaussian(k).sigma_y;
    raw[3 * k + 2] = em.gaussian(k).w;
  }
  Status r = files.addNpy("emotion_cells.npy", NpyDtype::kInt32, {n}, em.cells());
  if (r.ok())
    r = files.addNpy("emotion.npy", NpyDtype::kFloat32, {n, 3}, raw);
  return r;
}

/// feature_cells.npy + features.npy and labels.npy, those the map has.
Status stageFeaturesAndLabels(const E2Map& map, StagedFiles& files)
{
  const FeatureLayer& f = map.features();
  Status r = Status::success();
  if (f.dim() > 0)
  {
    r = files.addNpy("feature_cells.npy", NpyDtype::kInt32, {f.count()}, f.cells());
    if (r.ok())
      r = files.addNpy("features.npy", NpyDtype::kFloat16, {f.count(), static_cast<std::size_t>(f.dim())},
                       f.halfData());
  }
  const GridGeometry& g = map.geometry();
  if (r.ok() && !map.labels().empty())
    r = files.addNpy("labels.npy", NpyDtype::kUint16,
                     {static_cast<std::size_t>(g.height()), static_cast<std::size_t>(g.width())}, map.labels());
  return r;
}
}  // namespace

Status saveMap(const E2Map& map, const std::string& dir)
{
  const std::string err = map.geometry().validate();
  if (!err.empty())
    return Status::failure(ErrorCode::kInvalidInput, dir + ": cannot save an empty/invalid map (" + err + ")");
  Status r = io::makeDirs(dir);
  if (!r.ok())
    return r;
  StagedFiles files(dir);
  r = stageOccupancy(map, files);
  if (r.ok())
    r = stageEmotion(map.emotion(), files);
  if (r.ok())
    r = stageFeaturesAndLabels(map, files);
  if (r.ok())
    r = files.addBytes("e2map.yaml", headerText(map));  // added last: renamed last
  if (r.ok())
    r = files.commit();
  if (!r.ok())
    return r;
  if (map.features().dim() <= 0)
  {
    std::remove(io::joinPath(dir, "features.npy").c_str());
    std::remove(io::joinPath(dir, "feature_cells.npy").c_str());
  }
  if (map.labels().empty())
    std::remove(io::joinPath(dir, "labels.npy").c_str());
  io::syncDir(dir);
  return Status::success("saved E2Map " + dir);
}

}  // namespace e2map

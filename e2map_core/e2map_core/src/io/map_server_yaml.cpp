#include <e2map_core/io/map_server_yaml.hpp>

#include <cmath>
#include <sstream>

#include "io/fs.hpp"
#include "io/yaml_fields.hpp"

namespace e2map
{
namespace
{
Status invalid(const std::string& msg)
{
  return Status::failure(ErrorCode::kInvalidInput, msg);
}

/// `negate` as 0/1 or true/false.
Status readNegate(const YAML::Node& y, const std::string& path, bool& negate)
{
  if (!y["negate"])
    return Status::success();
  int as_int = 0;
  bool as_bool = false;
  if (io::getScalar(y, "negate", as_int, path, false).ok())
    negate = as_int != 0;
  else if (io::getScalar(y, "negate", as_bool, path, false).ok())
    negate = as_bool;
  else
    return invalid(path + ": bad value for 'negate' (0/1 or true/false)");
  return Status::success();
}

/// The YAML's keys, checked; info.image_path resolved against the YAML's folder.
Status readInfo(const std::string& path, MapServerInfo& info)
{
  YAML::Node y;
  Status r = io::loadYaml(path, y);
  if (r.ok())
    r = io::getScalar(y, "image", info.image, path, true);
  if (r.ok())
    r = io::getScalar(y, "resolution", info.resolution, path, true);
  if (r.ok())
    r = io::getOrigin(y, info.origin, path);
  if (r.ok())
    r = io::getScalar(y, "occupied_thresh", info.occupied_thresh, path, false);
  if (r.ok())
    r = io::getScalar(y, "free_thresh", info.free_thresh, path, false);
  if (r.ok())
    r = io::getScalar(y, "mode", info.mode, path, false);
  if (r.ok())
    r = readNegate(y, path, info.negate);
  if (!r.ok())
    return r;
  if (!std::isfinite(info.resolution) || info.resolution <= 0.0)
    return invalid(path + ": resolution must be finite and > 0 (got " + std::to_string(info.resolution) + ")");
  if (!(info.occupied_thresh >= 0.0 && info.occupied_thresh <= 1.0 && info.free_thresh >= 0.0 &&
        info.free_thresh <= 1.0 && info.free_thresh <= info.occupied_thresh))
    return invalid(path + ": thresholds must satisfy 0 <= free_thresh <= occupied_thresh <= 1");
  if (info.mode != "trinary" && info.mode != "scale" && info.mode != "raw")
    return invalid(path + ": unknown mode '" + info.mode + "' (trinary, scale or raw)");
  if (info.image.empty())
    return invalid(path + ": empty 'image'");
  info.image_path = io::joinPath(io::dirName(path), info.image);
  return Status::success();
}

/// The cell value of grey pixel v.
int8_t cellValue(uint8_t v, const MapServerInfo& info, bool graded)
{
  if (info.mode == "raw")
  {
    if (v > 100)
      return kUnknownCell;
    return graded ? static_cast<int8_t>(v) : (v >= 50 ? kOccupiedCell : kFreeCell);
  }
  const double p = info.negate ? v / 255.0 : (255.0 - v) / 255.0;
  if (p > info.occupied_thresh)
    return kOccupiedCell;
  if (p < info.free_thresh)
    return kFreeCell;
  if (graded && info.mode == "scale" && info.occupied_thresh - info.free_thresh > 1e-12)
    return static_cast<int8_t>(std::lround(99.0 * (p - info.free_thresh) / (info.occupied_thresh - info.free_thresh)));
  return kUnknownCell;
}
}  // namespace

Status loadMapServerYaml(const std::string& yaml_path, OccupancyMap& map, MapServerValues values,
                         const MapImageReader& read_image)
{
  MapServerInfo info;
  Status r = readInfo(yaml_path, info);
  if (!r.ok())
    return r;
  MapImage img;
  r = read_image(info.image_path, img);
  if (!r.ok())
    return r;
  if (!img.consistent())
    return invalid(info.image_path + ": image size does not match its pixels");
  OccupancyMap out;
  out.geometry = GridGeometry(info.resolution, info.origin[0], info.origin[1], img.width, img.height);
  const std::string err = out.geometry.validate();
  if (!err.empty())
    return invalid(yaml_path + ": " + err);
  const bool graded = values == MapServerValues::kOccupancyGrid;
  out.occupancy.assign(out.geometry.size(), kUnknownCell);
  for (int row = 0; row < img.height; ++row)
    for (int ix = 0; ix < img.width; ++ix)
      out.occupancy[out.geometry.index(ix, img.height - 1 - row)] =
          cellValue(img.pixels[static_cast<std::size_t>(row) * img.width + ix], info, graded);
  out.info = info;
  map = std::move(out);
  return Status::success();
}

MapImage occupancyImage(const GridGeometry& g, const std::vector<int8_t>& occ)
{
  MapImage img;
  img.width = g.width();
  img.height = g.height();
  img.pixels.resize(g.size());
  for (int iy = 0; iy < g.height(); ++iy)
  {
    const int row = g.height() - 1 - iy;
    for (int ix = 0; ix < g.width(); ++ix)
    {
      const int8_t v = occ[g.index(ix, iy)];
      img.pixels[static_cast<std::size_t>(row) * g.width() + ix] =
          v == kOccupiedCell ? 0 : (v == kFreeCell ? 254 : 205);
    }
  }
  return img;
}

std::string mapServerYamlText(const std::string& image, const GridGeometry& g)
{
  std::ostringstream os;
  os << "image: " << image << "\n"
     << "resolution: " << io::yamlDouble(g.resolution()) << "\n"
     << "origin: [" << io::yamlDouble(g.originX()) << ", " << io::yamlDouble(g.originY()) << ", 0.0]\n"
     << "negate: 0\n"
     << "occupied_thresh: 0.65\n"
     << "free_thresh: 0.196\n";
  return os.str();
}

Status saveMapServerYaml(const std::string& dir, const std::string& base, const GridGeometry& geometry,
                         const std::vector<int8_t>& occupancy)
{
  if (occupancy.size() != geometry.size())
    return invalid(io::joinPath(dir, base + ".pgm") + ": occupancy size does not match the grid");
  Status r = io::makeDirs(dir);
  if (r.ok())
    r = writeMapImage(io::joinPath(dir, base + ".pgm"), occupancyImage(geometry, occupancy));
  if (r.ok())
    r = io::atomicWrite(io::joinPath(dir, base + ".yaml"), mapServerYamlText(base + ".pgm", geometry));
  return r;
}

}  // namespace e2map

// Object labels of a map from an objects YAML and its label image (declared in
// e2map_directory.hpp).
#include <e2map_core/io/e2map_directory.hpp>

#include <e2map_core/io/image_io.hpp>

#include "io/fs.hpp"
#include "io/yaml_fields.hpp"

namespace e2map
{

Status loadObjectLabels(const std::string& objects_yaml, E2Map& map)
{
  YAML::Node y;
  std::string image;
  Status r = io::loadYaml(objects_yaml, y);
  if (r.ok())
    r = io::getScalar(y, "labels_image", image, objects_yaml, true);
  if (!r.ok())
    return r;
  std::vector<std::string> names;
  if (!y["label_names"])
    return Status::failure(ErrorCode::kInvalidInput, objects_yaml + ": missing key 'label_names'");
  try
  {
    names = y["label_names"].as<std::vector<std::string>>();
  }
  catch (const YAML::Exception&)
  {
    return Status::failure(ErrorCode::kInvalidInput, objects_yaml + ": 'label_names' must be a list of strings");
  }
  const std::string ip = io::joinPath(io::dirName(objects_yaml), image);
  MapImage img;
  r = readMapImage(ip, img);
  if (!r.ok())
    return r;
  const GridGeometry& g = map.geometry();
  if (img.width != g.width() || img.height != g.height())
    return Status::failure(ErrorCode::kInvalidInput,
                           ip + ": wrong shape " + std::to_string(img.width) + " x " + std::to_string(img.height) +
                               ", the map is " + std::to_string(g.width()) + " x " + std::to_string(g.height()));
  std::vector<uint16_t> labels(g.size());
  for (int row = 0; row < img.height; ++row)
    for (int ix = 0; ix < img.width; ++ix)
      labels[g.index(ix, img.height - 1 - row)] = img.pixels[static_cast<std::size_t>(row) * img.width + ix];
  const std::string err = map.setLabels(std::move(labels), std::move(names));
  return err.empty() ? Status::success() : Status::failure(ErrorCode::kInvalidInput, ip + ": " + err);
}

}  // namespace e2map

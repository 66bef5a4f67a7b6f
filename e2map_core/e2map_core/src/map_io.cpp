#include <e2map_core/map_io.hpp>

#include <e2map_core/npy.hpp>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

namespace e2map
{

/// Fills an E2Map's members directly (the loader has already validated everything).
class MapIoAccess
{
public:
  static void assign(E2Map& map, GridGeometry geometry, std::string frame_id, std::vector<int8_t> occupancy,
                     FeatureLayer features, std::string encoder, std::vector<uint16_t> labels,
                     std::vector<std::string> names, EmotionField emotion)
  {
    map.geometry_ = geometry;
    map.frame_id_ = std::move(frame_id);
    map.occupancy_ = std::move(occupancy);
    map.features_ = std::move(features);
    map.encoder_ = std::move(encoder);
    map.labels_ = std::move(labels);
    map.label_names_ = std::move(names);
    map.emotion_ = std::move(emotion);
  }
};

namespace
{
std::string joinPath(const std::string& dir, const std::string& name)
{
  if (dir.empty() || (!name.empty() && name[0] == '/'))
    return name;
  return dir.back() == '/' ? dir + name : dir + "/" + name;
}

std::string dirName(const std::string& path)
{
  const std::size_t p = path.find_last_of('/');
  if (p == std::string::npos)
    return ".";
  return p == 0 ? "/" : path.substr(0, p);
}

bool isDir(const std::string& path)
{
  struct stat st;
  return ::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

bool isFile(const std::string& path)
{
  struct stat st;
  return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}


bool makeDirs(const std::string& path, std::string& err)
{
  if (path.empty() || isDir(path))
    return true;
  const std::string parent = dirName(path);
  if (parent != path && !makeDirs(parent, err))
    return false;
  if (::mkdir(path.c_str(), 0755) != 0 && errno != EEXIST)
  {
    err = path + ": cannot create directory (" + std::strerror(errno) + ")";
    return false;
  }
  return true;
}

/// Writes bytes to `path` and fsyncs it.
std::string writeFileSynced(const std::string& path, const std::string& bytes)
{
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0)
    return path + ": cannot create (" + std::strerror(errno) + ")";
  const char* p = bytes.data();
  std::size_t left = bytes.size();
  while (left > 0)
  {
    const ssize_t w = ::write(fd, p, left);
    if (w < 0)
    {
      if (errno == EINTR)
        continue;
      const std::string e = std::strerror(errno);
      ::close(fd);
      return path + ": write failed (" + e + ")";
    }
    p += w;
    left -= static_cast<std::size_t>(w);
  }
  if (::fsync(fd) != 0)
  {
    const std::string e = std::strerror(errno);
    ::close(fd);
    return path + ": fsync failed (" + e + ")";
  }
  if (::close(fd) != 0)
    return path + ": close failed (" + std::strerror(errno) + ")";
  return "";
}

std::string renameInto(const std::string& tmp, const std::string& path)
{
  if (std::rename(tmp.c_str(), path.c_str()) != 0)
  {
    const std::string e = std::strerror(errno);
    std::remove(tmp.c_str());
    return path + ": rename from " + tmp + " failed (" + e + ")";
  }
  return "";
}

void syncDir(const std::string& dir)
{
  const int fd = ::open(dir.c_str(), O_RDONLY);
  if (fd >= 0)
  {
    ::fsync(fd);
    ::close(fd);
  }
}

std::string atomicWrite(const std::string& path, const std::string& bytes)
{
  const std::string tmp = path + ".tmp";
  std::string err = writeFileSynced(tmp, bytes);
  if (!err.empty())
  {
    std::remove(tmp.c_str());
    return err;
  }
  err = renameInto(tmp, path);
  if (err.empty())
    syncDir(dirName(path));
  return err;
}

std::string pgmBytes(const PgmImage& image)
{
  std::string out = "P5\n" + std::to_string(image.width) + " " + std::to_string(image.height) + "\n255\n";
  out.append(reinterpret_cast<const char*>(image.pixels.data()), image.pixels.size());
  return out;
}

/// Reads the next PGM header token, skipping whitespace and # comments.
bool pgmToken(const std::string& data, std::size_t& pos, std::string& tok)
{
  tok.clear();
  while (pos < data.size())
  {
    const char c = data[pos];
    if (c == '#')
    {
      while (pos < data.size() && data[pos] != '\n')
        ++pos;
    }
    else if (std::isspace(static_cast<unsigned char>(c)))
      ++pos;
    else
      break;
  }
  while (pos < data.size() && !std::isspace(static_cast<unsigned char>(data[pos])) && data[pos] != '#')
    tok.push_back(data[pos++]);
  return !tok.empty();
}

bool parsePositiveInt(const std::string& s, long& v)
{
  if (s.empty() || s.size() > 9 || s.find_first_not_of("0123456789") != std::string::npos)
    return false;
  v = std::stol(s);
  return true;
}

bool readWholeFile(const std::string& path, std::string& data, std::string& err)
{
  std::ifstream f(path, std::ios::binary);
  if (!f)
  {
    err = path + ": " + (isFile(path) ? "cannot open" : "missing file");
    return false;
  }
  std::ostringstream ss;
  ss << f.rdbuf();
  data = ss.str();
  return true;
}

/// Loads a YAML file; "" or a message naming the file.
std::string loadYaml(const std::string& path, YAML::Node& node)
{
  if (!isFile(path))
    return path + ": missing file";
  try
  {
    node = YAML::LoadFile(path);
  }
  catch (const YAML::Exception& e)
  {
    return path + ": bad YAML (" + e.what() + ")";
  }
  if (!node.IsMap())
    return path + ": bad YAML (expected a mapping at the top level)";
  return "";
}

template <typename T>
bool getScalar(const YAML::Node& node, const std::string& key, T& out, std::string& err, const std::string& path,
               bool required)
{
  const YAML::Node v = node[key];
  if (!v || v.IsNull())  // absent or "key:" / "key: null" -> default
  {
    if (required)
      err = path + ": missing key '" + key + "'";
    return !required;
  }
  try
  {
    out = v.as<T>();
  }
  catch (const YAML::Exception&)
  {
    err = path + ": bad value for '" + key + "'";
    return false;
  }
  return true;
}

bool getOrigin(const YAML::Node& node, double origin[3], std::string& err, const std::string& path)
{
  const YAML::Node o = node["origin"];
  if (!o)
  {
    err = path + ": missing key 'origin'";
    return false;
  }
  if (!o.IsSequence() || o.size() < 2 || o.size() > 3)
  {
    err = path + ": 'origin' must be [x, y, yaw]";
    return false;
  }
  try
  {
    origin[0] = o[0].as<double>();
    origin[1] = o[1].as<double>();
    origin[2] = o.size() > 2 ? o[2].as<double>() : 0.0;
  }
  catch (const YAML::Exception&)
  {
    err = path + ": 'origin' must hold numbers";
    return false;
  }
  if (!std::isfinite(origin[0]) || !std::isfinite(origin[1]) || !std::isfinite(origin[2]))
  {
    err = path + ": 'origin' must be finite";
    return false;
  }
  if (origin[2] != 0.0)
  {
    err = path + ": origin yaw " + std::to_string(origin[2]) + " is not supported (must be 0)";
    return false;
  }
  return true;
}

/// Shortest of 15..17 significant digits that reads back as exactly v.
std::string yamlDouble(double v)
{
  std::string s;
  for (int precision = 15; precision <= 17; ++precision)
  {
    std::ostringstream os;
    os.precision(precision);
    os << v;
    s = os.str();
    if (std::strtod(s.c_str(), nullptr) == v)
      break;
  }
  if (s.find_first_of(".eEn") == std::string::npos)
    s += ".0";
  return s;
}

std::string yamlString(const std::string& s)
{
  std::string out = "\"";
  for (char c : s)
  {
    if (c == '"' || c == '\\')
      out.push_back('\\');
    out.push_back(c);
  }
  return out + "\"";
}

PgmImage occupancyToPgm(const GridGeometry& g, const std::vector<int8_t>& occ)
{
  PgmImage img;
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

std::string mapServerYaml(const std::string& image, const GridGeometry& g)
{
  std::ostringstream os;
  os << "image: " << image << "\n"
     << "resolution: " << yamlDouble(g.resolution()) << "\n"
     << "origin: [" << yamlDouble(g.originX()) << ", " << yamlDouble(g.originY()) << ", 0.0]\n"
     << "negate: 0\n"
     << "occupied_thresh: 0.65\n"
     << "free_thresh: 0.196\n";
  return os.str();
}

template <typename T>
std::string saveNpyTmp(const std::string& path, NpyDtype dtype, const std::vector<std::size_t>& shape,
                       const std::vector<T>& data)
{
  std::string err = writeNpy(path + ".tmp", dtype, shape, data);
  if (!err.empty())
    std::remove((path + ".tmp").c_str());
  return err;
}

std::string shapeText(const std::vector<std::size_t>& s)
{
  std::string out = "(";
  for (std::size_t i = 0; i < s.size(); ++i)
    out += std::to_string(s[i]) + (i + 1 < s.size() ? ", " : "");
  return out + ")";
}

template <typename T>
std::string loadArray(const std::string& path, NpyDtype dtype, const std::vector<std::size_t>& shape,
                      std::vector<T>& out)
{
  if (!isFile(path))
    return path + ": missing file";
  NpyHeader h;
  std::string err = readNpyHeader(path, h);
  if (!err.empty())
    return err;
  if (h.dtype != dtype)
    return path + ": wrong dtype " + npyDescr(h.dtype) + ", expected " + npyDescr(dtype);
  if (h.shape != shape)
    return path + ": wrong shape " + shapeText(h.shape) + ", expected " + shapeText(shape);
  return readNpy(path, dtype, h, out);
}
}  // namespace

IoResult readPgm(const std::string& path, PgmImage& image)
{
  std::string data, err;
  if (!readWholeFile(path, data, err))
    return IoResult::failure(err);
  std::size_t pos = 0;
  std::string magic, ws, hs, ms;
  if (!pgmToken(data, pos, magic) || (magic != "P5" && magic != "P2"))
    return IoResult::failure(path + ": not a PGM image (magic '" + magic.substr(0, 2) + "', expected P5 or P2)");
  long w = 0, h = 0, maxval = 0;
  if (!pgmToken(data, pos, ws) || !pgmToken(data, pos, hs) || !pgmToken(data, pos, ms))
    return IoResult::failure(path + ": truncated PGM header");
  if (!parsePositiveInt(ws, w) || !parsePositiveInt(hs, h) || w <= 0 || h <= 0)
    return IoResult::failure(path + ": bad PGM size '" + ws + " " + hs + "'");
  if (!parsePositiveInt(ms, maxval) || maxval <= 0 || maxval > 255)
    return IoResult::failure(path + ": unsupported PGM maxval '" + ms + "' (8-bit images only, 1..255)");
  if (static_cast<double>(w) * static_cast<double>(h) > 2147483647.0)
    return IoResult::failure(path + ": PGM too large");
  const std::size_t n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  PgmImage img;
  img.width = static_cast<int>(w);
  img.height = static_cast<int>(h);
  img.pixels.resize(n);
  if (magic == "P5")
  {
    ++pos;  // the single whitespace after maxval
    if (data.size() < pos + n)
      return IoResult::failure(path + ": truncated PGM: " + std::to_string(data.size() > pos ? data.size() - pos : 0) +
                               " pixel bytes, expected " + std::to_string(n) + " (" + ws + " x " + hs + ")");
    std::memcpy(img.pixels.data(), data.data() + pos, n);
  }
  else
  {
    std::string tok;
    for (std::size_t i = 0; i < n; ++i)
    {
      long v = 0;
      if (!pgmToken(data, pos, tok))
        return IoResult::failure(path + ": truncated PGM: " + std::to_string(i) + " pixels, expected " +
                                 std::to_string(n));
      if (!parsePositiveInt(tok, v) || v > maxval)
        return IoResult::failure(path + ": bad PGM pixel '" + tok + "'");
      img.pixels[i] = static_cast<uint8_t>(v);
    }
  }
  if (maxval != 255)
    for (auto& p : img.pixels)
      p = static_cast<uint8_t>(std::min<long>(255, (static_cast<long>(p) * 255 + maxval / 2) / maxval));
  image = std::move(img);
  return IoResult::success();
}

IoResult writePgm(const std::string& path, const PgmImage& image)
{
  if (image.width <= 0 || image.height <= 0 ||
      image.pixels.size() != static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height))
    return IoResult::failure(path + ": image size does not match its pixels");
  const std::string err = atomicWrite(path, pgmBytes(image));
  return err.empty() ? IoResult::success() : IoResult::failure(err);
}

IoResult loadMapServerYaml(const std::string& yaml_path, OccupancyMap& map, MapServerValues values,
                           const MapImageReader& read_image)
{
  YAML::Node y;
  std::string err = loadYaml(yaml_path, y);
  if (!err.empty())
    return IoResult::failure(err);
  MapServerInfo info;
  int negate = 0;
  if (!getScalar(y, "image", info.image, err, yaml_path, true) ||
      !getScalar(y, "resolution", info.resolution, err, yaml_path, true) ||
      !getOrigin(y, info.origin, err, yaml_path) ||
      !getScalar(y, "occupied_thresh", info.occupied_thresh, err, yaml_path, false) ||
      !getScalar(y, "free_thresh", info.free_thresh, err, yaml_path, false) ||
      !getScalar(y, "mode", info.mode, err, yaml_path, false))
    return IoResult::failure(err);
  if (y["negate"])
  {
    bool b = false;
    if (getScalar(y, "negate", negate, err, yaml_path, false))
      info.negate = negate != 0;
    else if (err.clear(), getScalar(y, "negate", b, err, yaml_path, false))
      info.negate = b;
    else
      return IoResult::failure(yaml_path + ": bad value for 'negate' (0/1 or true/false)");
  }
  if (!std::isfinite(info.resolution) || info.resolution <= 0.0)
    return IoResult::failure(yaml_path + ": resolution must be finite and > 0 (got " +
                             std::to_string(info.resolution) + ")");
  if (!(info.occupied_thresh >= 0.0 && info.occupied_thresh <= 1.0 && info.free_thresh >= 0.0 &&
        info.free_thresh <= 1.0 && info.free_thresh <= info.occupied_thresh))
    return IoResult::failure(yaml_path + ": thresholds must satisfy 0 <= free_thresh <= occupied_thresh <= 1");
  if (info.mode != "trinary" && info.mode != "scale" && info.mode != "raw")
    return IoResult::failure(yaml_path + ": unknown mode '" + info.mode + "' (trinary, scale or raw)");
  if (info.image.empty())
    return IoResult::failure(yaml_path + ": empty 'image'");
  info.image_path = joinPath(dirName(yaml_path), info.image);
  PgmImage img;
  IoResult r = read_image(info.image_path, img);
  if (!r.ok)
    return r;
  if (img.width <= 0 || img.height <= 0 ||
      img.pixels.size() != static_cast<std::size_t>(img.width) * static_cast<std::size_t>(img.height))
    return IoResult::failure(info.image_path + ": image size does not match its pixels");
  const bool graded = values == MapServerValues::kOccupancyGrid;
  OccupancyMap out;
  out.geometry = GridGeometry(info.resolution, info.origin[0], info.origin[1], img.width, img.height);
  err = out.geometry.validate();
  if (!err.empty())
    return IoResult::failure(yaml_path + ": " + err);
  out.occupancy.assign(out.geometry.size(), kUnknownCell);
  for (int row = 0; row < img.height; ++row)
  {
    const int iy = img.height - 1 - row;
    for (int ix = 0; ix < img.width; ++ix)
    {
      const uint8_t v = img.pixels[static_cast<std::size_t>(row) * img.width + ix];
      int8_t o = kUnknownCell;
      if (info.mode == "raw")
      {
        if (v <= 100)
          o = graded ? static_cast<int8_t>(v) : (v >= 50 ? kOccupiedCell : kFreeCell);
      }
      else
      {
        const double p = info.negate ? v / 255.0 : (255.0 - v) / 255.0;
        if (p > info.occupied_thresh)
          o = kOccupiedCell;
        else if (p < info.free_thresh)
          o = kFreeCell;
        else if (graded && info.mode == "scale" && info.occupied_thresh - info.free_thresh > 1e-12)
          o = static_cast<int8_t>(
              std::lround(99.0 * (p - info.free_thresh) / (info.occupied_thresh - info.free_thresh)));
      }
      out.occupancy[out.geometry.index(ix, iy)] = o;
    }
  }
  out.info = info;
  map = std::move(out);
  return IoResult::success();
}

IoResult saveMapServerYaml(const std::string& dir, const std::string& base, const GridGeometry& geometry,
                           const std::vector<int8_t>& occupancy)
{
  if (occupancy.size() != geometry.size())
    return IoResult::failure(joinPath(dir, base + ".pgm") + ": occupancy size does not match the grid");
  std::string err;
  if (!makeDirs(dir, err))
    return IoResult::failure(err);
  IoResult r = writePgm(joinPath(dir, base + ".pgm"), occupancyToPgm(geometry, occupancy));
  if (!r.ok)
    return r;
  err = atomicWrite(joinPath(dir, base + ".yaml"), mapServerYaml(base + ".pgm", geometry));
  return err.empty() ? IoResult::success() : IoResult::failure(err);
}

bool isE2MapPath(const std::string& path)
{
  if (isDir(path))
    return isFile(joinPath(path, "e2map.yaml"));
  if (!isFile(path))
    return false;
  const std::size_t slash = path.find_last_of('/');
  const std::string base = slash == std::string::npos ? path : path.substr(slash + 1);
  if (base == "e2map.yaml")
    return true;
  YAML::Node y;
  if (!loadYaml(path, y).empty())
    return false;
  return y["format"] && y["format"].IsScalar() && y["format"].as<std::string>() == "e2map";
}

IoResult loadE2MapDirectory(const std::string& path, E2Map& map)
{
  const std::string dir = isDir(path) ? path : dirName(path);
  const std::string hp = isDir(path) ? joinPath(path, "e2map.yaml") : path;
  YAML::Node y;
  std::string err = loadYaml(hp, y);
  if (!err.empty())
    return IoResult::failure(err);
  std::string format;
  int version = 0, width = 0, height = 0, feature_dim = 0;
  double resolution = 0.0, origin[3] = {0, 0, 0};
  std::string frame_id = "map", encoder;
  if (!getScalar(y, "format", format, err, hp, true) || !getScalar(y, "version", version, err, hp, true) ||
      !getScalar(y, "resolution", resolution, err, hp, true) || !getOrigin(y, origin, err, hp) ||
      !getScalar(y, "width", width, err, hp, true) || !getScalar(y, "height", height, err, hp, true) ||
      !getScalar(y, "feature_dim", feature_dim, err, hp, false) ||
      !getScalar(y, "encoder", encoder, err, hp, false) || !getScalar(y, "frame_id", frame_id, err, hp, false))
    return IoResult::failure(err);
  if (format != "e2map")
    return IoResult::failure(hp + ": 'format' is '" + format + "', expected 'e2map'");
  if (version != 1)
    return IoResult::failure(hp + ": unsupported version " + std::to_string(version) + " (this library reads 1)");
  if (!std::isfinite(resolution) || resolution <= 0.0)
    return IoResult::failure(hp + ": resolution must be finite and > 0 (got " + std::to_string(resolution) + ")");
  if (width <= 0 || height <= 0)
    return IoResult::failure(hp + ": width and height must be > 0 (got " + std::to_string(width) + " x " +
                             std::to_string(height) + ")");
  if (feature_dim < 0)
    return IoResult::failure(hp + ": feature_dim must be >= 0 (got " + std::to_string(feature_dim) + ")");
  const GridGeometry geometry(resolution, origin[0], origin[1], width, height);
  err = geometry.validate();
  if (!err.empty())
    return IoResult::failure(hp + ": " + err);

  std::vector<std::string> label_names;
  if (y["label_names"] && !y["label_names"].IsNull())
  {
    try
    {
      label_names = y["label_names"].as<std::vector<std::string>>();
    }
    catch (const YAML::Exception&)
    {
      return IoResult::failure(hp + ": 'label_names' must be a list of strings");
    }
  }
  EmotionConfig cfg;
  if (y["emotion"] && !y["emotion"].IsNull())
  {
    const YAML::Node e = y["emotion"];
    if (!e.IsMap())
      return IoResult::failure(hp + ": 'emotion' must be a mapping");
    std::string rule = widenRuleName(cfg.rule);
    if (!getScalar(e, "sigma0", cfg.sigma0, err, hp, false) ||
        !getScalar(e, "threshold", cfg.threshold, err, hp, false) ||
        !getScalar(e, "temperature", cfg.temperature, err, hp, false) ||
        !getScalar(e, "sigma_max", cfg.sigma_max, err, hp, false) || !getScalar(e, "rule", rule, err, hp, false) ||
        !getScalar(e, "neighbours", cfg.neighbours, err, hp, false) ||
        !getScalar(e, "score_min", cfg.score_min, err, hp, false) ||
        !getScalar(e, "score_max", cfg.score_max, err, hp, false))
      return IoResult::failure(err + " (in 'emotion')");
    if (!parseWidenRule(rule, cfg.rule))
      return IoResult::failure(hp + ": unknown emotion rule '" + rule + "' (weber_fechner or linear)");
  }
  err = cfg.validate(resolution);
  if (!err.empty())
    return IoResult::failure(hp + ": " + err);

  // Occupancy (map_server YAML + PGM), must agree with the header.
  const std::string occ_yaml = joinPath(dir, "occupancy.yaml");
  OccupancyMap occ;
  IoResult r = loadMapServerYaml(occ_yaml, occ);
  if (!r.ok)
    return r;
  if (occ.geometry.width() != width || occ.geometry.height() != height)
    return IoResult::failure(occ.info.image_path + ": wrong shape " + std::to_string(occ.geometry.width()) + " x " +
                             std::to_string(occ.geometry.height()) + ", the header says " + std::to_string(width) +
                             " x " + std::to_string(height));
  if (std::abs(occ.geometry.resolution() - resolution) > 1e-9 * resolution ||
      std::abs(occ.geometry.originX() - origin[0]) > 1e-9 || std::abs(occ.geometry.originY() - origin[1]) > 1e-9)
    return IoResult::failure(occ_yaml + ": resolution/origin differ from " + hp);
  std::vector<int32_t> occupied;
  for (std::size_t i = 0; i < occ.occupancy.size(); ++i)
    if (occ.occupancy[i] == kOccupiedCell)
      occupied.push_back(static_cast<int32_t>(i));

  // Emotion parameters (both files, or neither: then initialised from the occupancy).
  EmotionField field;
  const std::string ep = joinPath(dir, "emotion.npy"), cp = joinPath(dir, "emotion_cells.npy");
  if (!isFile(ep) && !isFile(cp))
  {
    err = field.initialize(geometry, occupied, cfg);
    if (!err.empty())
      return IoResult::failure(hp + ": " + err);
  }
  else
  {
    const std::size_t n = occupied.size();
    std::vector<int32_t> cells;
    std::vector<float> raw;
    err = loadArray(cp, NpyDtype::kInt32, {n}, cells);
    if (err.empty())
      err = loadArray(ep, NpyDtype::kFloat32, {n, 3}, raw);
    if (!err.empty())
      return IoResult::failure(err + (err.find("wrong shape") != std::string::npos ?
                                          " (one entry per occupied cell of occupancy.pgm)" :
                                          ""));
    if (cells != occupied)
    {
      std::size_t k = 0;
      while (k < n && cells[k] == occupied[k])
        ++k;
      return IoResult::failure(cp + ": inconsistent with occupancy.pgm at entry " + std::to_string(k) + " (cell " +
                               std::to_string(cells[k]) + ", expected occupied cell " + std::to_string(occupied[k]) +
                               "; the list must be the occupied cells, sorted)");
    }
    std::vector<GaussianParams> params(n);
    for (std::size_t k = 0; k < n; ++k)
      params[k] = GaussianParams{raw[3 * k], raw[3 * k + 1], raw[3 * k + 2]};
    err = field.setGaussians(geometry, cells, params, cfg);
    if (!err.empty())
      return IoResult::failure(ep + ": " + err);
  }

  // Features.
  FeatureLayer features;
  const std::string fp = joinPath(dir, "features.npy"), fcp = joinPath(dir, "feature_cells.npy");
  if (feature_dim > 0)
  {
    NpyHeader h;
    if (!isFile(fcp))
      return IoResult::failure(fcp + ": missing file (feature_dim is " + std::to_string(feature_dim) + ")");
    err = readNpyHeader(fcp, h);
    if (!err.empty())
      return IoResult::failure(err);
    if (h.shape.size() != 1)
      return IoResult::failure(fcp + ": wrong shape " + shapeText(h.shape) + ", expected (M,)");
    const std::size_t m = h.shape[0];
    std::vector<int32_t> fcells;
    std::vector<uint16_t> fdata;
    err = loadArray(fcp, NpyDtype::kInt32, {m}, fcells);
    if (err.empty())
      err = loadArray(fp, NpyDtype::kFloat16, {m, static_cast<std::size_t>(feature_dim)}, fdata);
    if (!err.empty())
      return IoResult::failure(err);
    err = features.set(feature_dim, std::move(fcells), std::move(fdata), geometry.size());
    if (!err.empty())
      return IoResult::failure(fcp + ": " + err);
  }

  // Labels (optional).
  std::vector<uint16_t> labels;
  const std::string lp = joinPath(dir, "labels.npy");
  if (isFile(lp) || !label_names.empty())
  {
    err = loadArray(lp, NpyDtype::kUint16, {static_cast<std::size_t>(height), static_cast<std::size_t>(width)},
                    labels);
    if (!err.empty())
      return IoResult::failure(err + (label_names.empty() ? "" : " (the header lists label_names)"));
    for (std::size_t i = 0; i < labels.size(); ++i)
      if (labels[i] > label_names.size())
        return IoResult::failure(lp + ": label id " + std::to_string(labels[i]) + " at cell " + std::to_string(i) +
                                 " has no name in " + hp + " (" + std::to_string(label_names.size()) + " names)");
  }

  MapIoAccess::assign(map, geometry, frame_id, std::move(occ.occupancy), std::move(features), encoder,
                      std::move(labels), std::move(label_names), std::move(field));
  return IoResult::success("loaded E2Map " + dir);
}

IoResult loadMap(const std::string& path, const EmotionConfig& plain_config, E2Map& map)
{
  if (isE2MapPath(path))
    return loadE2MapDirectory(path, map);
  if (isDir(path))
    return IoResult::failure(joinPath(path, "e2map.yaml") + ": missing file (not an E2Map directory)");
  OccupancyMap occ;
  IoResult r = loadMapServerYaml(path, occ);
  if (!r.ok)
    return r;
  E2Map fresh;
  std::string err = fresh.create(occ.geometry, occ.occupancy, plain_config);
  if (!err.empty())
    return IoResult::failure(path + ": " + err);
  map = std::move(fresh);
  return IoResult::success("loaded map_server map " + path + " (no features; emotion initialised)");
}

IoResult saveMap(const E2Map& map, const std::string& dir)
{
  const GridGeometry& g = map.geometry();
  std::string err = g.validate();
  if (!err.empty())
    return IoResult::failure(dir + ": cannot save an empty/invalid map (" + err + ")");
  if (!makeDirs(dir, err))
    return IoResult::failure(err);
  std::vector<std::string> written;  // final names whose .tmp is ready
  auto cleanup = [&]() {
    for (const auto& f : written)
      std::remove((f + ".tmp").c_str());
  };

  // occupancy.pgm + occupancy.yaml
  const std::string pgm = joinPath(dir, "occupancy.pgm"), oyaml = joinPath(dir, "occupancy.yaml");
  err = writeFileSynced(pgm + ".tmp", pgmBytes(occupancyToPgm(g, map.occupancy())));
  if (err.empty())
  {
    written.push_back(pgm);
    err = writeFileSynced(oyaml + ".tmp", mapServerYaml("occupancy.pgm", g));
    if (err.empty())
      written.push_back(oyaml);
  }
  // emotion
  const EmotionField& em = map.emotion();
  const std::size_t n = em.count();
  if (err.empty())
  {
    const std::string p = joinPath(dir, "emotion_cells.npy");
    err = saveNpyTmp(p, NpyDtype::kInt32, {n}, em.cells());
    if (err.empty())
      written.push_back(p);
  }
  if (err.empty())
  {
    std::vector<float> raw(3 * n);
    for (std::size_t k = 0; k < n; ++k)
    {
      raw[3 * k] = em.gaussian(k).sigma_x;
      raw[3 * k + 1] = em.gaussian(k).sigma_y;
      raw[3 * k + 2] = em.gaussian(k).w;
    }
    const std::string p = joinPath(dir, "emotion.npy");
    err = saveNpyTmp(p, NpyDtype::kFloat32, {n, 3}, raw);
    if (err.empty())
      written.push_back(p);
  }
  // features
  const FeatureLayer& f = map.features();
  const bool has_features = f.dim() > 0;
  if (err.empty() && has_features)
  {
    const std::string p = joinPath(dir, "feature_cells.npy");
    err = saveNpyTmp(p, NpyDtype::kInt32, {f.count()}, f.cells());
    if (err.empty())
    {
      written.push_back(p);
      const std::string q = joinPath(dir, "features.npy");
      err = saveNpyTmp(q, NpyDtype::kFloat16, {f.count(), static_cast<std::size_t>(f.dim())}, f.halfData());
      if (err.empty())
        written.push_back(q);
    }
  }
  // labels
  const bool has_labels = !map.labels().empty();
  if (err.empty() && has_labels)
  {
    const std::string p = joinPath(dir, "labels.npy");
    err = saveNpyTmp(p, NpyDtype::kUint16,
                     {static_cast<std::size_t>(g.height()), static_cast<std::size_t>(g.width())}, map.labels());
    if (err.empty())
      written.push_back(p);
  }
  // header
  const std::string hp = joinPath(dir, "e2map.yaml");
  if (err.empty())
  {
    const EmotionConfig& c = map.emotionConfig();
    std::ostringstream os;
    os << "format: e2map\nversion: 1\n"
       << "frame_id: " << yamlString(map.frameId()) << "\n"
       << "resolution: " << yamlDouble(g.resolution()) << "\n"
       << "origin: [" << yamlDouble(g.originX()) << ", " << yamlDouble(g.originY()) << ", 0.0]\n"
       << "width: " << g.width() << "\nheight: " << g.height() << "\n"
       << "feature_dim: " << (has_features ? f.dim() : 0) << "\n"
       << "encoder: " << yamlString(map.encoder()) << "\n"
       << "label_names: [";
    for (std::size_t k = 0; k < map.labelNames().size(); ++k)
      os << (k ? ", " : "") << yamlString(map.labelNames()[k]);
    os << "]\n"
       << "emotion:\n"
       << "  sigma0: " << yamlDouble(c.sigma0) << "\n"
       << "  threshold: " << yamlDouble(c.threshold) << "\n"
       << "  temperature: " << yamlDouble(c.temperature) << "\n"
       << "  sigma_max: " << yamlDouble(c.sigma_max) << "\n"
       << "  rule: " << widenRuleName(c.rule) << "\n"
       << "  neighbours: " << c.neighbours << "\n"
       << "  score_min: " << yamlDouble(c.score_min) << "\n"
       << "  score_max: " << yamlDouble(c.score_max) << "\n";
    err = writeFileSynced(hp + ".tmp", os.str());
    if (err.empty())
      written.push_back(hp);
  }
  if (!err.empty())
  {
    cleanup();
    return IoResult::failure(err);
  }
  // Rename data files first, the header last.
  for (const auto& p : written)
  {
    err = renameInto(p + ".tmp", p);
    if (!err.empty())
    {
      cleanup();
      return IoResult::failure(err);
    }
  }
  if (!has_features)
  {
    std::remove(joinPath(dir, "features.npy").c_str());
    std::remove(joinPath(dir, "feature_cells.npy").c_str());
  }
  if (!has_labels)
    std::remove(joinPath(dir, "labels.npy").c_str());
  syncDir(dir);
  return IoResult::success("saved E2Map " + dir);
}

IoResult loadObjectLabels(const std::string& objects_yaml, E2Map& map)
{
  YAML::Node y;
  std::string err = loadYaml(objects_yaml, y);
  if (!err.empty())
    return IoResult::failure(err);
  std::string image;
  if (!getScalar(y, "labels_image", image, err, objects_yaml, true))
    return IoResult::failure(err);
  std::vector<std::string> names;
  try
  {
    if (!y["label_names"])
      return IoResult::failure(objects_yaml + ": missing key 'label_names'");
    names = y["label_names"].as<std::vector<std::string>>();
  }
  catch (const YAML::Exception&)
  {
    return IoResult::failure(objects_yaml + ": 'label_names' must be a list of strings");
  }
  const std::string ip = joinPath(dirName(objects_yaml), image);
  PgmImage img;
  IoResult r = readPgm(ip, img);
  if (!r.ok)
    return r;
  const GridGeometry& g = map.geometry();
  if (img.width != g.width() || img.height != g.height())
    return IoResult::failure(ip + ": wrong shape " + std::to_string(img.width) + " x " + std::to_string(img.height) +
                             ", the map is " + std::to_string(g.width()) + " x " + std::to_string(g.height()));
  std::vector<uint16_t> labels(g.size());
  for (int row = 0; row < img.height; ++row)
    for (int ix = 0; ix < img.width; ++ix)
      labels[g.index(ix, img.height - 1 - row)] = img.pixels[static_cast<std::size_t>(row) * img.width + ix];
  err = map.setLabels(std::move(labels), std::move(names));
  if (!err.empty())
    return IoResult::failure(ip + ": " + err);
  return IoResult::success();
}

}  // namespace e2map

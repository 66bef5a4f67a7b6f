// Python module e2map_mapping (pybind11): the RGB-D map builder of e2map_core with numpy
// arrays in and out. Bad input raises ValueError with the core's message; the builder is
// then unchanged. API: see README "Map builder".
#include <e2map_core/mapping/map_builder.hpp>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstring>
#include <string>

namespace py = pybind11;
using e2map::mapping::CameraIntrinsics;
using e2map::mapping::Frame;
using e2map::mapping::ImageView;
using e2map::mapping::IntegrateResult;
using e2map::mapping::MapBuilder;
using e2map::mapping::MapBuilderConfig;

namespace
{

template <typename T>
using CArray = py::array_t<T, py::array::c_style | py::array::forcecast>;

/// `obj` as a C-contiguous array of T with `ndim` dimensions, or ValueError naming `name`.
template <typename T>
CArray<T> asArray(const py::object& obj, int ndim, const char* name, const char* shape)
{
  CArray<T> a;
  try
  {
    a = CArray<T>::ensure(obj);
  }
  catch (const py::error_already_set&)
  {
    throw py::value_error(std::string(name) + " must be a numeric array " + shape);
  }
  if (!a || a.ndim() != ndim)
    throw py::value_error(std::string(name) + " must be a " + std::to_string(ndim) + "-D array " + shape);
  return a;
}

/// The numpy dtype kind of `obj` ('f' float, 'u'/'i' integer, ...), or 0 if it is no array.
char kindOf(const py::object& obj)
{
  if (!py::isinstance<py::array>(obj))
    return 0;
  return py::reinterpret_borrow<py::array>(obj).dtype().kind();
}

/// Ids as uint16, refusing non-integer arrays and values outside [0, 65535].
CArray<uint16_t> idsArray(const py::object& obj)
{
  const char kind = kindOf(obj);
  if (kind != 'u' && kind != 'i')
    throw py::value_error("ids must be an integer array uint16 [h, w]");
  const py::array a = py::reinterpret_borrow<py::array>(obj);
  if (a.dtype().itemsize() > 2 || kind == 'i')
  {
    if (a.size() > 0 && (a.attr("min")().cast<long long>() < 0 || a.attr("max")().cast<long long>() > 65535))
      throw py::value_error("ids must lie in [0, 65535]");
  }
  return asArray<uint16_t>(obj, 2, "ids", "uint16 [h, w]");
}

py::dict integrate(MapBuilder& b, const py::object& depth_obj, const CameraIntrinsics& k, const py::object& pose_obj,
                   const py::object& ids_obj, const py::object& table_obj, const py::object& features_obj)
{
  if (kindOf(depth_obj) != 'f')
    throw py::value_error("depth must be a float array in metres, float32 [h, w] (convert millimetres first)");
  const CArray<float> depth = asArray<float>(depth_obj, 2, "depth", "float32 [h, w]");
  const CArray<double> pose = asArray<double>(pose_obj, 2, "T_map_optical", "float64 [4, 4]");
  if (pose.shape(0) != 4 || pose.shape(1) != 4)
    throw py::value_error("T_map_optical must be a 4 x 4 matrix");
  Frame f;
  f.depth = ImageView<float>{depth.data(), static_cast<int>(depth.shape(1)), static_cast<int>(depth.shape(0)), 1};
  f.intrinsics = k;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c)
      f.T_map_optical(r, c) = pose.at(r, c);
  CArray<uint16_t> ids;
  CArray<float> table, features;
  if (!ids_obj.is_none())
  {
    ids = idsArray(ids_obj);
    f.ids = ImageView<uint16_t>{ids.data(), static_cast<int>(ids.shape(1)), static_cast<int>(ids.shape(0)), 1};
  }
  if (!table_obj.is_none())
  {
    table = asArray<float>(table_obj, 2, "table", "float32 [n_ids, feature_dim]");
    f.table = ImageView<float>{table.data(), static_cast<int>(table.shape(1)), static_cast<int>(table.shape(0)), 1};
  }
  if (!features_obj.is_none())
  {
    features = asArray<float>(features_obj, 3, "features", "float32 [fh, fw, feature_dim]");
    f.features = ImageView<float>{features.data(), static_cast<int>(features.shape(1)),
                                  static_cast<int>(features.shape(0)), static_cast<int>(features.shape(2))};
  }
  IntegrateResult r;
  {
    py::gil_scoped_release release;
    r = b.integrate(f);
  }
  if (!r.ok())
    throw py::value_error(r.message);
  py::dict st;
  st["pixels"] = r.stats.pixels;
  st["points"] = r.stats.points;
  st["points_filtered"] = r.stats.points_filtered;
  st["skipped_nan"] = r.stats.skipped_nan;
  st["skipped_range"] = r.stats.skipped_range;
  st["outside_map"] = r.stats.outside_map;
  st["feature_points"] = r.stats.feature_points;
  st["cells_updated"] = r.stats.cells_updated;
  return st;
}

/// A new numpy array of `shape` holding a copy of `v`.
template <typename T>
py::array_t<T> toNumpy(const std::vector<T>& v, std::vector<py::ssize_t> shape)
{
  py::array_t<T> a(shape);
  if (!v.empty())
    std::memcpy(a.mutable_data(), v.data(), v.size() * sizeof(T));
  return a;
}

void bindConfig(py::module& m)
{
  py::enum_<e2map::mapping::InsertionMode>(m, "InsertionMode", "How a scan's voxel keys are collected.")
      .value("SCAN_KEYS", e2map::mapping::InsertionMode::kScanKeys)
      .value("OCTOMAP_DISCRETE", e2map::mapping::InsertionMode::kOctomapDiscrete)
      .value("OCTOMAP_RAYS", e2map::mapping::InsertionMode::kOctomapRays);
  py::class_<MapBuilderConfig> c(m, "MapBuilderConfig", "Map builder parameters (see the C++ header for units).");
  c.def(py::init<>());
#define E2MAP_FIELD(name) c.def_readwrite(#name, &MapBuilderConfig::name)
  E2MAP_FIELD(resolution);
  E2MAP_FIELD(origin_x);
  E2MAP_FIELD(origin_y);
  E2MAP_FIELD(width);
  E2MAP_FIELD(height);
  E2MAP_FIELD(min_depth);
  E2MAP_FIELD(max_depth);
  E2MAP_FIELD(pixel_stride);
  E2MAP_FIELD(filter_min_z);
  E2MAP_FIELD(filter_max_z);
  E2MAP_FIELD(voxel_size);
  E2MAP_FIELD(octomap_resolution);
  E2MAP_FIELD(prob_hit);
  E2MAP_FIELD(prob_miss);
  E2MAP_FIELD(clamping_min);
  E2MAP_FIELD(clamping_max);
  E2MAP_FIELD(occupied_threshold);
  E2MAP_FIELD(carve_free_space);
  E2MAP_FIELD(max_ray_length);
  E2MAP_FIELD(insertion);
  E2MAP_FIELD(carve_voxel_size);
  E2MAP_FIELD(band_min_z);
  E2MAP_FIELD(band_max_z);
  E2MAP_FIELD(free_max_z);
  E2MAP_FIELD(close_cells);
  E2MAP_FIELD(open_cells);
  E2MAP_FIELD(feature_depth_power);
  E2MAP_FIELD(surface_offset);
#undef E2MAP_FIELD
  c.def(
      "validate",
      [](const MapBuilderConfig& cfg) {
        const e2map::Status s = cfg.validate();
        if (!s.ok())
          throw py::value_error(s.message);
      },
      "Raises ValueError naming the first bad field.");
}

void bindIntrinsics(py::module& m)
{
  py::class_<CameraIntrinsics>(m, "CameraIntrinsics", "Pinhole intrinsics: K = [fx 0 cx; 0 fy cy; 0 0 1].")
      .def(py::init([](int w, int h, double fx, double fy, double cx, double cy) {
             return CameraIntrinsics{w, h, fx, fy, cx, cy};
           }),
           py::arg("width"), py::arg("height"), py::arg("fx"), py::arg("fy"), py::arg("cx"), py::arg("cy"))
      .def_readwrite("width", &CameraIntrinsics::width)
      .def_readwrite("height", &CameraIntrinsics::height)
      .def_readwrite("fx", &CameraIntrinsics::fx)
      .def_readwrite("fy", &CameraIntrinsics::fy)
      .def_readwrite("cx", &CameraIntrinsics::cx)
      .def_readwrite("cy", &CameraIntrinsics::cy);
}

void bindBuilder(py::module& m)
{
  py::class_<MapBuilder>(m, "MapBuilder", "RGB-D frames -> OctoMap -> 2-D occupancy and per-cell features.")
      .def(py::init<const MapBuilderConfig&, int>(), py::arg("config"), py::arg("feature_dim") = 0)
      .def("integrate", &integrate, py::arg("depth"), py::arg("K"), py::arg("T_map_optical"),
           py::arg("ids") = py::none(), py::arg("table") = py::none(), py::arg("features") = py::none(),
           "Integrates one frame; returns a stats dict; ValueError (state unchanged) on bad input.")
      .def(
          "occupancy",
          [](const MapBuilder& b) {
            return toNumpy(b.occupancy(), {b.geometry().height(), b.geometry().width()});
          },
          "int8 [height, width], row 0 at the origin: -1 unknown, 0 free, 100 occupied.")
      .def(
          "features",
          [](const MapBuilder& b) {
            const auto f = b.features();
            const py::ssize_t n = static_cast<py::ssize_t>(f.first.size());
            return py::make_tuple(toNumpy(f.first, {n}), toNumpy(f.second, {n, b.featureDim()}));
          },
          "(cells int32 [M] ascending iy * width + ix, features float32 [M, D]).")
      .def(
          "label_ids",
          [](const MapBuilder& b) {
            return toNumpy(b.labelIds(), {b.geometry().height(), b.geometry().width()});
          },
          "uint16 [height, width]: id with the largest accumulated weight, 0 = none.")
      .def("reset", &MapBuilder::reset, "Forgets every frame.")
      .def_property_readonly("frames", &MapBuilder::frames)
      .def_property_readonly("feature_dim", &MapBuilder::featureDim)
      .def_property_readonly("config", &MapBuilder::config);
}

}  // namespace

PYBIND11_MODULE(e2map_mapping, m)
{
  m.doc() = "E2Map RGB-D map builder (PCL, OctoMap, OpenCV; ROS-free).";
  bindConfig(m);
  bindIntrinsics(m);
  bindBuilder(m);
}

// The only file of the core library that sees OpenCV (built as its own object target).
#include <e2map_core/io/image_io.hpp>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "io/fs.hpp"

namespace e2map
{
namespace
{
/// What the first bytes of a file say it is, for messages.
std::string formatName(const std::string& data)
{
  if (data.size() >= 2 && data[0] == 'P' && (data[1] == '2' || data[1] == '5'))
    return "PGM";
  if (data.size() >= 2 && data[0] == 'P' && data[1] >= '1' && data[1] <= '6')
    return "PNM";
  if (data.size() >= 4 && data.compare(1, 3, "PNG") == 0)
    return "PNG";
  return "image";
}

/// Grey value of pixel (row, col) of an 8-bit image with 1 to 4 channels.
uint8_t greyAt(const cv::Mat& m, int row, int col)
{
  const uint8_t* p = m.ptr<uint8_t>(row) + static_cast<std::size_t>(col) * m.channels();
  if (m.channels() < 3)  // grey, or grey + alpha
    return p[0];
  return static_cast<uint8_t>((static_cast<int>(p[0]) + p[1] + p[2] + 1) / 3);  // rounded mean of B, G, R
}

/// An 8-bit version of a decoded image; false if its depth is not 8 or 16 bits.
bool toEightBit(const cv::Mat& decoded, cv::Mat& out)
{
  if (decoded.depth() == CV_8U)
  {
    out = decoded;
    return true;
  }
  if (decoded.depth() != CV_16U)
    return false;
  decoded.convertTo(out, CV_8U, 255.0 / 65535.0);  // rounds to nearest
  return true;
}
}  // namespace

Status readMapImage(const std::string& path, MapImage& image)
{
  std::string data;
  Status r = io::readWholeFile(path, data);
  if (!r.ok())
    return r;
  cv::Mat decoded;
  try
  {
    decoded = cv::imdecode(cv::Mat(1, static_cast<int>(data.size()), CV_8U, &data[0]), cv::IMREAD_UNCHANGED);
  }
  catch (const cv::Exception& e)
  {
    return Status::failure(ErrorCode::kInvalidInput, path + ": cannot decode the image (" + e.what() + ")");
  }
  if (decoded.empty())
    return Status::failure(ErrorCode::kInvalidInput, path + ": cannot decode the image: damaged or truncated " +
                                                         formatName(data) + " (or a format OpenCV cannot read)");
  cv::Mat m;
  if (!toEightBit(decoded, m) || m.channels() > 4)
    return Status::failure(ErrorCode::kInvalidInput, path + ": unsupported image type (" +
                                                         std::to_string(decoded.channels()) + " channels of depth " +
                                                         std::to_string(decoded.depth()) +
                                                         "; 8- or 16-bit grey, grey+alpha, BGR or BGRA only)");
  MapImage out;
  out.width = m.cols;
  out.height = m.rows;
  out.pixels.resize(static_cast<std::size_t>(m.cols) * static_cast<std::size_t>(m.rows));
  for (int row = 0; row < m.rows; ++row)
    for (int col = 0; col < m.cols; ++col)
      out.pixels[static_cast<std::size_t>(row) * m.cols + col] = greyAt(m, row, col);
  image = std::move(out);
  return Status::success();
}

Status encodeMapImage(const std::string& path, const MapImage& image, std::string& bytes)
{
  if (!image.consistent())
    return Status::failure(ErrorCode::kInvalidInput, path + ": image size does not match its pixels");
  const std::size_t dot = path.find_last_of('.');
  const std::size_t slash = path.find_last_of('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash))
    return Status::failure(ErrorCode::kInvalidInput, path + ": no file extension to choose the image format by");
  // OpenCV only reads the pixels through this header; the const_cast never writes.
  const cv::Mat m(image.height, image.width, CV_8UC1, const_cast<uint8_t*>(image.pixels.data()));
  std::vector<uchar> encoded;
  try
  {
    if (!cv::imencode(path.substr(dot), m, encoded))
      return Status::failure(ErrorCode::kInvalidInput, path + ": OpenCV cannot encode this image format");
  }
  catch (const cv::Exception& e)
  {
    return Status::failure(ErrorCode::kInvalidInput, path + ": cannot encode the image (" + e.what() + ")");
  }
  bytes.assign(encoded.begin(), encoded.end());
  return Status::success();
}

Status writeMapImage(const std::string& path, const MapImage& image)
{
  std::string bytes;
  const Status r = encodeMapImage(path, image, bytes);
  return r.ok() ? io::atomicWrite(path, bytes) : r;
}

}  // namespace e2map

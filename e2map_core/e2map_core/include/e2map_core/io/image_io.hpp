#pragma once
// Map images (map_server maps, object label images): read and written through OpenCV's
// codecs (PGM, PNG, BMP, TIFF, ... whatever the installed OpenCV decodes), seen by the
// library only through this header (no OpenCV types in it).

#include <cstdint>
#include <string>
#include <vector>

#include <e2map_core/result.hpp>

namespace e2map
{

/// An 8-bit grey image, rows top to bottom as in the file.
struct MapImage
{
  int width = 0;
  int height = 0;
  std::vector<uint8_t> pixels;  ///< row-major, first row = top of the image

  /// True if width, height > 0 and pixels holds width * height values.
  bool consistent() const
  {
    return width > 0 && height > 0 &&
           pixels.size() == static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  }
};

/// Reads an image file into 8-bit grey pixels, the way map_server reads a map image:
///  - decoded unchanged (cv::IMREAD_UNCHANGED: no EXIF rotation, no colour conversion);
///  - a colour pixel becomes the rounded mean of its B, G, R values (map_server's plain
///    average, not OpenCV's weighted IMREAD_GRAYSCALE luminance);
///  - an alpha channel (grey+alpha or BGRA) is dropped: the pixel reads by its colour alone.
///    (map_server's trinary mode averages alpha in with the colours and its scale mode
///    reads a fully transparent pixel between the thresholds as unknown; here transparency
///    carries no meaning, so a map should mark unknown cells by colour, as map_saver does);
///  - 16-bit images are scaled to 8 bits (v * 255 / 65535, rounded); PGM maxval < 255 is
///    scaled to 0..255 by the decoder; other depths (float) are refused.
/// Fails with kNotFound "<path>: missing file", or kInvalidInput naming the file when it
/// cannot be decoded ("damaged or truncated PGM", ...). `image` is unchanged on failure.
Status readMapImage(const std::string& path, MapImage& image);

/// Encodes a grey image as the extension of `path` says (".pgm" = binary P5 with maxval
/// 255, ".png", ...) into `bytes`; nothing is written.
Status encodeMapImage(const std::string& path, const MapImage& image, std::string& bytes);

/// Writes a grey image atomically (unique temporary file, fsync, rename), encoded by
/// OpenCV as the extension of `path` says (".pgm" = binary P5 with maxval 255, ".png", ...).
Status writeMapImage(const std::string& path, const MapImage& image);

}  // namespace e2map

// Map images through OpenCV (e2map_core/io/image_io.hpp): PGM (binary and ASCII), PNG,
// colour and alpha as map_server reads them, 16-bit, damaged files, atomic writes.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <e2map_core/io/image_io.hpp>

#include "map_io_test_helpers.hpp"

using namespace e2map;
using namespace e2map::test;

namespace
{
/// A temporary folder per test.
class ImageIo : public TempDirTest
{
};
}  // namespace

TEST_F(ImageIo, AsciiPgm)
{
  writeText(dir_ + "/a.pgm", "P2\n# comment\n3 2\n15\n0 15 7\n15 15 0\n");
  MapImage img;
  const Status r = readMapImage(dir_ + "/a.pgm", img);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(img.width, 3);
  EXPECT_EQ(img.height, 2);
  EXPECT_EQ(img.pixels, (std::vector<uint8_t>{0, 255, 119, 255, 255, 0}));  // scaled to 0..255
  writeText(dir_ + "/b.pgm", "P6\n3 2\n255\n");
  EXPECT_FALSE(readMapImage(dir_ + "/b.pgm", img).ok());
  EXPECT_EQ(img.pixels, (std::vector<uint8_t>{0, 255, 119, 255, 255, 0}));  // unchanged on failure
}

TEST_F(ImageIo, PgmAndPngRoundTrip)
{
  MapImage img;
  img.width = 5;
  img.height = 3;
  for (int i = 0; i < 15; ++i)
    img.pixels.push_back(static_cast<uint8_t>(17 * i));
  for (const char* name : {"/x.pgm", "/x.png", "/x.bmp"})
  {
    ASSERT_TRUE(writeMapImage(dir_ + name, img).ok()) << name;
    MapImage back;
    const Status r = readMapImage(dir_ + name, back);
    ASSERT_TRUE(r.ok()) << r.message;
    EXPECT_EQ(back.width, 5);
    EXPECT_EQ(back.height, 3);
    EXPECT_EQ(back.pixels, img.pixels) << name;
  }
  // PGM is written as binary P5, maxval 255, no comment (the E2Map format's occupancy.pgm).
  EXPECT_EQ(readText(dir_ + "/x.pgm").substr(0, 11), "P5\n5 3\n255\n");
  EXPECT_EQ(readText(dir_ + "/x.pgm").size(), 11u + 15u);
  EXPECT_FALSE(hasTemporaryFiles(dir_));
}

TEST_F(ImageIo, ColourIsAveragedToGrey)
{
  // 3 x 1 BGR: plain (rounded) mean of the channels as map_server does, not luminance.
  cv::Mat bgr(1, 3, CV_8UC3);
  bgr.at<cv::Vec3b>(0, 0) = cv::Vec3b(0, 0, 255);      // red: 85
  bgr.at<cv::Vec3b>(0, 1) = cv::Vec3b(10, 20, 31);     // 61 / 3 = 20.33 -> 20
  bgr.at<cv::Vec3b>(0, 2) = cv::Vec3b(254, 254, 254);  // grey stays grey
  ASSERT_TRUE(cv::imwrite(dir_ + "/c.png", bgr));
  MapImage img;
  Status r = readMapImage(dir_ + "/c.png", img);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(img.pixels, (std::vector<uint8_t>{85, 20, 254}));
  // BGRA: the alpha channel is dropped, a transparent pixel reads by its colour.
  cv::Mat bgra(1, 2, CV_8UC4);
  bgra.at<cv::Vec4b>(0, 0) = cv::Vec4b(0, 0, 0, 0);
  bgra.at<cv::Vec4b>(0, 1) = cv::Vec4b(200, 210, 220, 128);
  ASSERT_TRUE(cv::imwrite(dir_ + "/a.png", bgra));
  r = readMapImage(dir_ + "/a.png", img);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(img.pixels, (std::vector<uint8_t>{0, 210}));
  // A colour map_server map: red (p = 0.667) occupied, white free.
  writeText(dir_ + "/c.yaml", "image: c.png\nresolution: 0.1\norigin: [0, 0, 0]\n");
  OccupancyMap occ;
  r = loadMapServerYaml(dir_ + "/c.yaml", occ);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(occ.occupancy, (std::vector<int8_t>{kOccupiedCell, kOccupiedCell, kFreeCell}));
}

TEST_F(ImageIo, SixteenBitIsScaledToEightBit)
{
  cv::Mat m(1, 3, CV_16UC1);
  m.at<uint16_t>(0, 0) = 0;
  m.at<uint16_t>(0, 1) = 65535;
  m.at<uint16_t>(0, 2) = 257 * 100;
  ASSERT_TRUE(cv::imwrite(dir_ + "/s.png", m));
  MapImage img;
  const Status r = readMapImage(dir_ + "/s.png", img);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(img.pixels, (std::vector<uint8_t>{0, 255, 100}));
}

TEST_F(ImageIo, FailuresNameTheFile)
{
  MapImage img;
  Status r = readMapImage(dir_ + "/none.png", img);
  EXPECT_EQ(r.code, ErrorCode::kNotFound);
  EXPECT_EQ(r.message, dir_ + "/none.png: missing file");
  writeText(dir_ + "/t.pgm", "P5\n4 3\n255\n" + std::string(7, '\x10'));
  r = readMapImage(dir_ + "/t.pgm", img);
  EXPECT_EQ(r.code, ErrorCode::kInvalidInput);
  EXPECT_NE(r.message.find(dir_ + "/t.pgm: cannot decode the image: damaged or truncated PGM"), std::string::npos)
      << r.message;
  writeText(dir_ + "/n.png", "not an image at all");
  r = readMapImage(dir_ + "/n.png", img);
  EXPECT_FALSE(r.ok());
  EXPECT_NE(r.message.find(dir_ + "/n.png"), std::string::npos) << r.message;

  MapImage bad;
  bad.width = 2;
  bad.height = 2;
  bad.pixels = {1, 2, 3};
  r = writeMapImage(dir_ + "/bad.pgm", bad);
  EXPECT_EQ(r.code, ErrorCode::kInvalidInput);
  EXPECT_NE(r.message.find("image size does not match its pixels"), std::string::npos);
  bad.pixels.push_back(4);
  EXPECT_FALSE(writeMapImage(dir_ + "/noext", bad).ok());
  EXPECT_FALSE(writeMapImage(dir_ + "/x.unknownformat", bad).ok());
  r = writeMapImage(dir_ + "/no/such/dir/x.pgm", bad);
  EXPECT_EQ(r.code, ErrorCode::kIoError);
  EXPECT_FALSE(exists(dir_ + "/x.unknownformat"));
  EXPECT_FALSE(hasTemporaryFiles(dir_));
}

int main(int argc, char** argv)
{
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}

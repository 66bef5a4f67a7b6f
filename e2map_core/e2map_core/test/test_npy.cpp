// .npy reader/writer (NumPy format 1.0/2.0, little-endian, C order).
#include <gtest/gtest.h>

#include <e2map_core/npy.hpp>

#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

using namespace e2map;

namespace
{
class Npy : public ::testing::Test
{
protected:
  void SetUp() override
  {
    char tmpl[] = "/tmp/e2map_test_npy_XXXXXX";
    ASSERT_NE(mkdtemp(tmpl), nullptr);
    dir_ = tmpl;
  }
  void TearDown() override
  {
    for (const auto& f : files_)
      std::remove(f.c_str());
    ::rmdir(dir_.c_str());
  }
  std::string path(const std::string& name)
  {
    files_.push_back(dir_ + "/" + name);
    return files_.back();
  }
  void writeRaw(const std::string& p, const std::string& bytes)
  {
    std::ofstream f(p, std::ios::binary);
    f << bytes;
  }
  /// A .npy file written by hand, the way numpy 1.x writes it (v1.0, header padded to 64).
  std::string handMade(const std::string& dict, const std::string& data)
  {
    std::string d = dict;
    while ((10 + d.size() + 1) % 64 != 0)
      d.push_back(' ');
    d.push_back('\n');
    std::string h("\x93NUMPY\x01\x00", 8);
    h.push_back(static_cast<char>(d.size() & 0xff));
    h.push_back(static_cast<char>(d.size() >> 8));
    return h + d + data;
  }
  std::string dir_;
  std::vector<std::string> files_;
};
}  // namespace

TEST_F(Npy, RoundTripEveryDtype)
{
  const std::vector<float> f = {1.5f, -2.25f, 3.0e-8f, 65504.0f, 0.0f, -0.0f};
  const std::vector<int32_t> i = {-2147483647 - 1, -1, 0, 7, 2147483647};
  const std::vector<uint16_t> u = {0, 1, 0x3c00, 0xffff};
  const std::vector<uint8_t> b = {0, 127, 255};
  NpyHeader h;
  std::vector<float> f2;
  std::vector<int32_t> i2;
  std::vector<uint16_t> u2, h2;
  std::vector<uint8_t> b2;
  ASSERT_EQ(writeNpy(path("f.npy"), NpyDtype::kFloat32, {2, 3}, f), "");
  ASSERT_EQ(readNpy(dir_ + "/f.npy", NpyDtype::kFloat32, h, f2), "");
  EXPECT_EQ(h.shape, (std::vector<std::size_t>{2, 3}));
  EXPECT_EQ(std::memcmp(f.data(), f2.data(), f.size() * 4), 0);
  ASSERT_EQ(writeNpy(path("i.npy"), NpyDtype::kInt32, {5}, i), "");
  ASSERT_EQ(readNpy(dir_ + "/i.npy", NpyDtype::kInt32, h, i2), "");
  EXPECT_EQ(i, i2);
  EXPECT_EQ(h.shape, (std::vector<std::size_t>{5}));
  ASSERT_EQ(writeNpy(path("u.npy"), NpyDtype::kUint16, {2, 2}, u), "");
  ASSERT_EQ(readNpy(dir_ + "/u.npy", NpyDtype::kUint16, h, u2), "");
  EXPECT_EQ(u, u2);
  ASSERT_EQ(writeNpy(path("h.npy"), NpyDtype::kFloat16, {4}, u), "");
  ASSERT_EQ(readNpy(dir_ + "/h.npy", NpyDtype::kFloat16, h, h2), "");
  EXPECT_EQ(u, h2);
  ASSERT_EQ(writeNpy(path("b.npy"), NpyDtype::kUint8, {3}, b), "");
  ASSERT_EQ(readNpy(dir_ + "/b.npy", NpyDtype::kUint8, h, b2), "");
  EXPECT_EQ(b, b2);
  // Empty array.
  ASSERT_EQ(writeNpy(path("e.npy"), NpyDtype::kInt32, {0}, std::vector<int32_t>{}), "");
  ASSERT_EQ(readNpy(dir_ + "/e.npy", NpyDtype::kInt32, h, i2), "");
  EXPECT_TRUE(i2.empty());
  EXPECT_EQ(h.shape, (std::vector<std::size_t>{0}));
}

TEST_F(Npy, HeaderLayoutIsNumpys)
{
  ASSERT_EQ(writeNpy(path("a.npy"), NpyDtype::kFloat16, {3, 2}, std::vector<uint16_t>(6, 0x3c00)), "");
  std::ifstream f(dir_ + "/a.npy", std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string s = ss.str();
  EXPECT_EQ(s.substr(0, 8), std::string("\x93NUMPY\x01\x00", 8));
  const std::size_t hlen = static_cast<unsigned char>(s[8]) | (static_cast<unsigned char>(s[9]) << 8);
  EXPECT_EQ((10 + hlen) % 64, 0u);
  EXPECT_EQ(s.size(), 10 + hlen + 12);
  EXPECT_EQ(s.substr(10, 59), "{'descr': '<f2', 'fortran_order': False, 'shape': (3, 2), }");
  EXPECT_EQ(s[10 + hlen - 1], '\n');
}

TEST_F(Npy, ReadsNumpyWrittenFiles)
{
  // Same bytes as numpy.save(np.arange(3, dtype='<i4')) and a 1-tuple shape without space.
  writeRaw(path("n.npy"), handMade("{'descr': '<i4', 'fortran_order': False, 'shape': (3,), }",
                                   std::string("\x00\x00\x00\x00\x01\x00\x00\x00\x02\x00\x00\x00", 12)));
  NpyHeader h;
  std::vector<int32_t> v;
  ASSERT_EQ(readNpy(dir_ + "/n.npy", NpyDtype::kInt32, h, v), "");
  EXPECT_EQ(v, (std::vector<int32_t>{0, 1, 2}));
  EXPECT_EQ(h.data_offset, 128u);  // 10 + 59 + padding, as numpy writes it
}

TEST_F(Npy, RejectsDamagedFiles)
{
  NpyHeader h;
  std::vector<float> v;
  const std::string four(16, '\0');
  writeRaw(path("fortran.npy"), handMade("{'descr': '<f4', 'fortran_order': True, 'shape': (2, 2), }", four));
  EXPECT_NE(readNpy(dir_ + "/fortran.npy", NpyDtype::kFloat32, h, v).find("Fortran"), std::string::npos);
  writeRaw(path("big.npy"), handMade("{'descr': '>f4', 'fortran_order': False, 'shape': (4,), }", four));
  EXPECT_NE(readNpy(dir_ + "/big.npy", NpyDtype::kFloat32, h, v).find("unsupported dtype '>f4'"), std::string::npos);
  writeRaw(path("f8.npy"), handMade("{'descr': '<f8', 'fortran_order': False, 'shape': (2,), }", four));
  EXPECT_NE(readNpy(dir_ + "/f8.npy", NpyDtype::kFloat32, h, v).find("unsupported dtype"), std::string::npos);
  writeRaw(path("short.npy"), handMade("{'descr': '<f4', 'fortran_order': False, 'shape': (5,), }", four));
  const std::string e = readNpy(dir_ + "/short.npy", NpyDtype::kFloat32, h, v);
  EXPECT_NE(e.find("short.npy"), std::string::npos);
  EXPECT_NE(e.find("truncated: 16 data bytes, the header announces 20"), std::string::npos) << e;
  writeRaw(path("long.npy"), handMade("{'descr': '<f4', 'fortran_order': False, 'shape': (3,), }", four));
  EXPECT_NE(readNpy(dir_ + "/long.npy", NpyDtype::kFloat32, h, v).find("4 bytes after"), std::string::npos);
  writeRaw(path("magic.npy"), "PK\x03\x04 not numpy");
  EXPECT_NE(readNpy(dir_ + "/magic.npy", NpyDtype::kFloat32, h, v).find("bad magic"), std::string::npos);
  writeRaw(path("tiny.npy"), "\x93NU");
  EXPECT_NE(readNpy(dir_ + "/tiny.npy", NpyDtype::kFloat32, h, v).find("truncated"), std::string::npos);
  writeRaw(path("shape.npy"), handMade("{'descr': '<f4', 'fortran_order': False, 'shape': (2, x), }", four));
  EXPECT_NE(readNpy(dir_ + "/shape.npy", NpyDtype::kFloat32, h, v).find("bad .npy shape"), std::string::npos);
  EXPECT_NE(readNpy(dir_ + "/none.npy", NpyDtype::kFloat32, h, v).find("cannot open"), std::string::npos);
  // Right file, wrong expected dtype.
  std::vector<int32_t> iv;
  writeRaw(path("ok.npy"), handMade("{'descr': '<f4', 'fortran_order': False, 'shape': (4,), }", four));
  EXPECT_NE(readNpy(dir_ + "/ok.npy", NpyDtype::kInt32, h, iv).find("wrong dtype <f4, expected <i4"),
            std::string::npos);
  EXPECT_TRUE(v.empty());  // never filled by a failed read
  // Writer checks the shape.
  EXPECT_NE(writeNpy(path("w.npy"), NpyDtype::kFloat32, {2, 2}, std::vector<float>(3)), "");
}

int main(int argc, char** argv)
{
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}

#include <e2map_core/npy.hpp>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <sstream>

namespace e2map
{
namespace
{
std::string fail(const std::string& path, const std::string& what)
{
  return path + ": " + what;
}

bool parseDescr(const std::string& d, NpyDtype& dtype)
{
  if (d == "<f2")
    dtype = NpyDtype::kFloat16;
  else if (d == "<f4")
    dtype = NpyDtype::kFloat32;
  else if (d == "<i4")
    dtype = NpyDtype::kInt32;
  else if (d == "<u2")
    dtype = NpyDtype::kUint16;
  else if (d == "|u1" || d == "<u1" || d == "u1")
    dtype = NpyDtype::kUint8;
  else
    return false;
  return true;
}

/// Value text after 'key': in a numpy header dict.
bool findValue(const std::string& h, const std::string& key, std::size_t& pos)
{
  std::size_t k = h.find("'" + key + "'");
  if (k == std::string::npos)
    k = h.find("\"" + key + "\"");
  if (k == std::string::npos)
    return false;
  k = h.find(':', k);
  if (k == std::string::npos)
    return false;
  pos = k + 1;
  while (pos < h.size() && h[pos] == ' ')
    ++pos;
  return pos < h.size();
}

struct FileCloser
{
  void operator()(std::FILE* f) const
  {
    if (f)
      std::fclose(f);
  }
};
using FilePtr = std::unique_ptr<std::FILE, FileCloser>;
}  // namespace

std::string npyDescr(NpyDtype dtype)
{
  switch (dtype)
  {
    case NpyDtype::kFloat16:
      return "<f2";
    case NpyDtype::kFloat32:
      return "<f4";
    case NpyDtype::kInt32:
      return "<i4";
    case NpyDtype::kUint16:
      return "<u2";
    case NpyDtype::kUint8:
      return "|u1";
  }
  return "?";
}

std::size_t npyItemSize(NpyDtype dtype)
{
  switch (dtype)
  {
    case NpyDtype::kFloat16:
    case NpyDtype::kUint16:
      return 2;
    case NpyDtype::kFloat32:
    case NpyDtype::kInt32:
      return 4;
    case NpyDtype::kUint8:
      return 1;
  }
  return 0;
}

std::string readNpyHeader(const std::string& path, NpyHeader& header)
{
  FilePtr f(std::fopen(path.c_str(), "rb"));
  if (!f)
    return fail(path, std::string("cannot open (") + std::strerror(errno) + ")");
  unsigned char pre[10];
  const std::size_t got = std::fread(pre, 1, sizeof(pre), f.get());
  if (got < 8 || std::memcmp(pre, "\x93NUMPY", 6) != 0)
    return fail(path, got < 8 ? "truncated: too short for a .npy header" : "not a .npy file (bad magic)");
  const int major = pre[6];
  std::size_t hlen = 0, offset = 0;
  if (major == 1)
  {
    if (got < 10)
      return fail(path, "truncated .npy header");
    hlen = static_cast<std::size_t>(pre[8]) | (static_cast<std::size_t>(pre[9]) << 8);
    offset = 10;
  }
  else if (major == 2 || major == 3)
  {
    unsigned char more[2];
    if (got < 10 || std::fread(more, 1, 2, f.get()) != 2)
      return fail(path, "truncated .npy header");
    hlen = static_cast<std::size_t>(pre[8]) | (static_cast<std::size_t>(pre[9]) << 8) |
           (static_cast<std::size_t>(more[0]) << 16) | (static_cast<std::size_t>(more[1]) << 24);
    offset = 12;
  }
  else
    return fail(path, "unsupported .npy format version " + std::to_string(major));
  if (hlen > (1u << 20))
    return fail(path, "implausible .npy header length " + std::to_string(hlen));
  std::string h(hlen, '\0');
  if (std::fread(&h[0], 1, hlen, f.get()) != hlen)
    return fail(path, "truncated .npy header");
  std::size_t p = 0;
  if (!findValue(h, "descr", p) || (h[p] != '\'' && h[p] != '"'))
    return fail(path, "bad .npy header (no descr): " + h);
  const std::size_t q = h.find(h[p], p + 1);
  if (q == std::string::npos)
    return fail(path, "bad .npy header (descr): " + h);
  const std::string descr = h.substr(p + 1, q - p - 1);
  NpyHeader out;
  if (!parseDescr(descr, out.dtype))
    return fail(path, "unsupported dtype '" + descr + "' (supported: <f2 <f4 <i4 <u2 |u1, little-endian)");
  if (!findValue(h, "fortran_order", p))
    return fail(path, "bad .npy header (no fortran_order)");
  if (h.compare(p, 4, "True") == 0)
    return fail(path, "Fortran-order arrays are not supported (save with C order)");
  if (h.compare(p, 5, "False") != 0)
    return fail(path, "bad .npy header (fortran_order)");
  if (!findValue(h, "shape", p) || h[p] != '(')
    return fail(path, "bad .npy header (no shape)");
  const std::size_t e = h.find(')', p);
  if (e == std::string::npos)
    return fail(path, "bad .npy header (shape)");
  std::string dims = h.substr(p + 1, e - p - 1);
  std::stringstream ss(dims);
  std::string tok;
  while (std::getline(ss, tok, ','))
  {
    std::size_t a = tok.find_first_not_of(" \t");
    if (a == std::string::npos)
      continue;
    std::size_t b = tok.find_last_not_of(" \tL");
    tok = tok.substr(a, b - a + 1);
    if (tok.empty() || tok.find_first_not_of("0123456789") != std::string::npos)
      return fail(path, "bad .npy shape '(" + dims + ")'");
    out.shape.push_back(static_cast<std::size_t>(std::stoull(tok)));
  }
  out.data_offset = offset + hlen;
  header = out;
  return "";
}

template <typename T>
std::string readNpy(const std::string& path, NpyDtype expected, NpyHeader& header, std::vector<T>& out)
{
  NpyHeader h;
  std::string err = readNpyHeader(path, h);
  if (!err.empty())
    return err;
  if (h.dtype != expected)
    return fail(path, "wrong dtype " + npyDescr(h.dtype) + ", expected " + npyDescr(expected));
  if (npyItemSize(h.dtype) != sizeof(T))
    return fail(path, "internal: element size mismatch");
  struct stat st;
  if (::stat(path.c_str(), &st) != 0)
    return fail(path, std::string("cannot stat (") + std::strerror(errno) + ")");
  const std::size_t want = h.count() * sizeof(T);
  const std::size_t have =
      static_cast<std::size_t>(st.st_size) > h.data_offset ? static_cast<std::size_t>(st.st_size) - h.data_offset : 0;
  if (have < want)
    return fail(path,
                "truncated: " + std::to_string(have) + " data bytes, the header announces " + std::to_string(want));
  if (have > want)
    return fail(path, "inconsistent: " + std::to_string(have - want) + " bytes after the announced data");
  FilePtr f(std::fopen(path.c_str(), "rb"));
  if (!f || std::fseek(f.get(), static_cast<long>(h.data_offset), SEEK_SET) != 0)
    return fail(path, "cannot read data");
  std::vector<T> data(h.count());
  if (want > 0 && std::fread(data.data(), 1, want, f.get()) != want)
    return fail(path, "truncated while reading data");
  out.swap(data);
  header = h;
  return "";
}

std::string npyHeaderBytes(NpyDtype dtype, const std::vector<std::size_t>& shape)
{
  std::ostringstream sh;
  sh << "(";
  for (std::size_t i = 0; i < shape.size(); ++i)
    sh << shape[i] << (shape.size() == 1 ? "," : (i + 1 < shape.size() ? ", " : ""));
  sh << ")";
  std::string dict = "{'descr': '" + npyDescr(dtype) + "', 'fortran_order': False, 'shape': " + sh.str() + ", }";
  std::size_t total = 10 + dict.size() + 1;
  const std::size_t pad = (64 - total % 64) % 64;
  dict.append(pad, ' ');
  dict.push_back('\n');
  std::string head("\x93NUMPY\x01\x00", 8);
  head.push_back(static_cast<char>(dict.size() & 0xff));
  head.push_back(static_cast<char>((dict.size() >> 8) & 0xff));
  return head + dict;
}

template <typename T>
std::string writeNpy(const std::string& path, NpyDtype dtype, const std::vector<std::size_t>& shape,
                     const std::vector<T>& data)
{
  if (npyItemSize(dtype) != sizeof(T))
    return fail(path, "element size does not match dtype " + npyDescr(dtype));
  std::size_t n = 1;
  for (std::size_t s : shape)
    n *= s;
  if (n != data.size())
    return fail(path, "shape holds " + std::to_string(n) + " elements but data has " + std::to_string(data.size()));
  const std::string head = npyHeaderBytes(dtype, shape);
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0)
    return fail(path, std::string("cannot create (") + std::strerror(errno) + ")");
  auto write_all = [fd](const char* p, std::size_t len) {
    while (len > 0)
    {
      const ssize_t w = ::write(fd, p, len);
      if (w < 0)
      {
        if (errno == EINTR)
          continue;
        return false;
      }
      p += w;
      len -= static_cast<std::size_t>(w);
    }
    return true;
  };
  bool ok = write_all(head.data(), head.size()) &&
            write_all(reinterpret_cast<const char*>(data.data()), data.size() * sizeof(T)) && ::fsync(fd) == 0;
  const int saved = errno;
  ok = (::close(fd) == 0) && ok;
  if (!ok)
    return fail(path, std::string("write failed (") + std::strerror(saved) + ")");
  return "";
}

template std::string readNpy<uint16_t>(const std::string&, NpyDtype, NpyHeader&, std::vector<uint16_t>&);
template std::string readNpy<float>(const std::string&, NpyDtype, NpyHeader&, std::vector<float>&);
template std::string readNpy<int32_t>(const std::string&, NpyDtype, NpyHeader&, std::vector<int32_t>&);
template std::string readNpy<uint8_t>(const std::string&, NpyDtype, NpyHeader&, std::vector<uint8_t>&);
template std::string writeNpy<uint16_t>(const std::string&, NpyDtype, const std::vector<std::size_t>&,
                                        const std::vector<uint16_t>&);
template std::string writeNpy<float>(const std::string&, NpyDtype, const std::vector<std::size_t>&,
                                     const std::vector<float>&);
template std::string writeNpy<int32_t>(const std::string&, NpyDtype, const std::vector<std::size_t>&,
                                       const std::vector<int32_t>&);
template std::string writeNpy<uint8_t>(const std::string&, NpyDtype, const std::vector<std::size_t>&,
                                       const std::vector<uint8_t>&);

}  // namespace e2map

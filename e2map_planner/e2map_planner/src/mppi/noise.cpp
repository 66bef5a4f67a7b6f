#include "e2map_planner/mppi/noise.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace e2map
{
namespace mppi
{

namespace
{
uint64_t splitmix64(uint64_t& state)
{
  uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

inline uint32_t rotl(uint32_t x, int k)
{
  return (x << k) | (x >> (32 - k));
}
}  // namespace

GaussianNoise::GaussianNoise(uint64_t seed_value)
{
  // Ziggurat tables for 128 layers of equal area v under exp(-x^2/2), right edge r.
  const double m1 = 2147483648.0;
  const double r = 3.442619855899;
  const double v = 9.91256303526217e-3;
  double dn = r;
  double tn = dn;
  const double q = v / std::exp(-0.5 * dn * dn);
  kn_[0] = static_cast<uint32_t>((dn / q) * m1);
  kn_[1] = 0;
  wn_[0] = static_cast<float>(q / m1);
  wn_[127] = static_cast<float>(dn / m1);
  fn_[0] = 1.0f;
  fn_[127] = static_cast<float>(std::exp(-0.5 * dn * dn));
  for (int i = 126; i >= 1; --i)
  {
    dn = std::sqrt(-2.0 * std::log(v / dn + std::exp(-0.5 * dn * dn)));
    kn_[i + 1] = static_cast<uint32_t>((dn / tn) * m1);
    tn = dn;
    fn_[i] = static_cast<float>(std::exp(-0.5 * dn * dn));
    wn_[i] = static_cast<float>(dn / m1);
  }
  seed(seed_value);
}

void GaussianNoise::seed(uint64_t seed_value)
{
  uint64_t state = seed_value;
  for (int l = 0; l < kLanes; ++l)
  {
    const uint64_t a = splitmix64(state);
    const uint64_t b = splitmix64(state);
    s_[0][l] = static_cast<uint32_t>(a);
    s_[1][l] = static_cast<uint32_t>(a >> 32);
    s_[2][l] = static_cast<uint32_t>(b);
    s_[3][l] = static_cast<uint32_t>(b >> 32);
    if ((s_[0][l] | s_[1][l] | s_[2][l] | s_[3][l]) == 0U)
    {
      s_[0][l] = 1U;  // xoshiro must not start from the all-zero state
    }
  }
  pos_ = kBlock;
}

void GaussianNoise::refill()
{
  // xoshiro128+ (Blackman & Vigna), kLanes streams side by side so the compiler vectorises.
  uint32_t* s0 = s_[0];
  uint32_t* s1 = s_[1];
  uint32_t* s2 = s_[2];
  uint32_t* s3 = s_[3];
  for (int j = 0; j < kBlock; j += kLanes)
  {
    for (int l = 0; l < kLanes; ++l)
    {
      buf_[j + l] = s0[l] + s3[l];
      const uint32_t t = s1[l] << 9;
      s2[l] ^= s0[l];
      s3[l] ^= s1[l];
      s1[l] ^= s2[l];
      s0[l] ^= s3[l];
      s2[l] ^= t;
      s3[l] = rotl(s3[l], 11);
    }
  }
  pos_ = 0;
}

float GaussianNoise::uniform()
{
  return static_cast<float>(next() >> 8) * (1.0f / 16777216.0f);
}

namespace
{
inline uint32_t absBits(int32_t hz)
{
  return hz < 0 ? static_cast<uint32_t>(-static_cast<int64_t>(hz)) : static_cast<uint32_t>(hz);
}
}  // namespace

float GaussianNoise::tail(int32_t hz, uint32_t iz)
{
  constexpr double r = 3.442619855899;
  for (;;)
  {
    const double x = hz * static_cast<double>(wn_[iz]);
    if (iz == 0)
    {
      // Base strip: sample the tail beyond r (Marsaglia's exponential rejection).
      double tx, ty;
      do
      {
        tx = -std::log((static_cast<double>(next() >> 8) + 0.5) / 16777216.0) / r;
        ty = -std::log((static_cast<double>(next() >> 8) + 0.5) / 16777216.0);
      } while (ty + ty < tx * tx);
      return static_cast<float>(hz > 0 ? r + tx : -r - tx);
    }
    // Wedge: accept under the density.
    const double u = (static_cast<double>(next() >> 8) + 0.5) / 16777216.0;
    if (fn_[iz] + u * (fn_[iz - 1] - fn_[iz]) < std::exp(-0.5 * x * x))
    {
      return static_cast<float>(x);
    }
    hz = static_cast<int32_t>(next());
    iz = static_cast<uint32_t>(hz) & 127U;
    if (absBits(hz) < kn_[iz])
    {
      return static_cast<float>(hz) * wn_[iz];
    }
  }
}

float GaussianNoise::normal()
{
  const int32_t hz = static_cast<int32_t>(next());
  const uint32_t iz = static_cast<uint32_t>(hz) & 127U;
  if (absBits(hz) < kn_[iz])
  {
    return static_cast<float>(hz) * wn_[iz];
  }
  return tail(hz, iz);
}

void GaussianNoise::fill(Eigen::ArrayXXf& out, float stddev)
{
  float* data = out.data();
  const Eigen::Index n = out.size();
  // Branch-free fast path over whole blocks of raw draws; the few draws outside the
  // rectangles (about 1.2 %) are remembered and resolved afterwards, because resolving
  // them draws more numbers and may refill the block.
  std::vector<std::pair<Eigen::Index, int32_t>> rejected;
  Eigen::Index i = 0;
  while (i < n)
  {
    if (pos_ == kBlock)
      refill();
    const int m = static_cast<int>(std::min<Eigen::Index>(kBlock - pos_, n - i));
    const uint32_t* raw = buf_ + pos_;
    float* dst = data + i;
    for (int k = 0; k < m; ++k)
    {
      const int32_t hz = static_cast<int32_t>(raw[k]);
      const uint32_t iz = raw[k] & 127U;
      dst[k] = static_cast<float>(hz) * wn_[iz];
    }
    for (int k = 0; k < m; ++k)
    {
      const int32_t hz = static_cast<int32_t>(raw[k]);
      if (absBits(hz) >= kn_[raw[k] & 127U])
        rejected.emplace_back(i + k, hz);
    }
    pos_ += m;
    i += m;
  }
  for (const auto& r : rejected)
  {
    data[r.first] = tail(r.second, static_cast<uint32_t>(r.second) & 127U);
  }
  Eigen::Map<Eigen::ArrayXf>(data, n) *= stddev;
}

}  // namespace mppi
}  // namespace e2map

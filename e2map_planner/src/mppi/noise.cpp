#include "e2map_planner/mppi/noise.hpp"

#include <cmath>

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
  seed(seed_value);
}

void GaussianNoise::seed(uint64_t seed_value)
{
  uint64_t state = seed_value;
  const uint64_t a = splitmix64(state);
  const uint64_t b = splitmix64(state);
  s_[0] = static_cast<uint32_t>(a);
  s_[1] = static_cast<uint32_t>(a >> 32);
  s_[2] = static_cast<uint32_t>(b);
  s_[3] = static_cast<uint32_t>(b >> 32);
  if ((s_[0] | s_[1] | s_[2] | s_[3]) == 0U)
  {
    s_[0] = 1U;  // xoshiro must not start from the all-zero state
  }
}

uint32_t GaussianNoise::next()
{
  // xoshiro128+ (Blackman & Vigna).
  const uint32_t result = s_[0] + s_[3];
  const uint32_t t = s_[1] << 9;
  s_[2] ^= s_[0];
  s_[3] ^= s_[1];
  s_[1] ^= s_[2];
  s_[0] ^= s_[3];
  s_[2] ^= t;
  s_[3] = rotl(s_[3], 11);
  return result;
}

float GaussianNoise::uniform()
{
  return static_cast<float>(next() >> 8) * (1.0f / 16777216.0f);
}

void GaussianNoise::fill(Eigen::ArrayXXf& out, float stddev)
{
  const Eigen::Index n = out.size();
  if (n == 0)
  {
    return;
  }
  const Eigen::Index half = (n + 1) / 2;
  u1_.resize(half);
  u2_.resize(half);
  constexpr float kScale = 1.0f / 16777216.0f;
  for (Eigen::Index i = 0; i < half; ++i)
  {
    // u1 in (0, 1] so that log(u1) is finite; u2 in [0, 1).
    u1_[i] = static_cast<float>((next() >> 8) + 1U) * kScale;
    u2_[i] = static_cast<float>(next() >> 8) * kScale;
  }
  // Box-Muller, vectorised by Eigen: r = std * sqrt(-2 ln u1), angle = 2 pi u2.
  u1_ = (u1_.log() * -2.0f).sqrt() * stddev;
  u2_ *= static_cast<float>(2.0 * M_PI);
  Eigen::Map<Eigen::ArrayXf> flat(out.data(), n);
  flat.head(half) = u1_ * u2_.cos();
  const Eigen::Index rest = n - half;
  flat.tail(rest) = u1_.head(rest) * u2_.head(rest).sin();
}

}  // namespace mppi
}  // namespace e2map

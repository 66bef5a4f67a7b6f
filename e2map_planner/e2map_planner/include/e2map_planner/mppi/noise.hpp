#pragma once
// Gaussian control noise for MPPI (Williams et al., ICRA 2017): a xoshiro128+ uniform
// generator (Blackman & Vigna) feeding the ziggurat method of Marsaglia & Tsang (2000,
// "The Ziggurat Method for Generating Random Variables", 128 layers), which needs one
// 32-bit draw and one multiply for about 99 % of the samples.

#include <cstdint>

#include <Eigen/Core>

namespace e2map
{
namespace mppi
{

/// Fast seeded generator of standard normal samples (deterministic for a given seed).
/// Eight interleaved xoshiro128+ streams fill a block of raw 32-bit draws at a time.
class GaussianNoise
{
public:
  /// Seeds the generator (splitmix64 expansion of `seed` into the xoshiro state).
  explicit GaussianNoise(uint64_t seed = 1);

  /// Reseeds: the following draws repeat those after construction with the same seed.
  void seed(uint64_t seed);

  /// Fills `out` (any size) with independent N(0, stddev^2) samples.
  void fill(Eigen::ArrayXXf& out, float stddev);

  /// Next uniform float in [0, 1).
  float uniform();

  /// Next standard normal sample.
  float normal();

private:
  static constexpr int kLanes = 8;     ///< independent xoshiro128+ streams (SIMD friendly)
  static constexpr int kBlock = 1024;  ///< raw draws generated per refill

  uint32_t next()
  {
    if (pos_ == kBlock)
      refill();
    return buf_[pos_++];
  }
  void refill();
  float tail(int32_t hz, uint32_t iz);
  uint32_t s_[4][kLanes];
  uint32_t buf_[kBlock];
  int pos_ = kBlock;
  uint32_t kn_[128];  ///< ziggurat acceptance thresholds
  float wn_[128];     ///< layer widths / 2^31
  float fn_[128];     ///< exp(-x_i^2 / 2) at the layer edges
};

}  // namespace mppi
}  // namespace e2map

#pragma once
// Gaussian control noise for MPPI (Williams et al., ICRA 2017): a xoshiro128+ uniform
// generator and a vectorised Box-Muller transform over whole Eigen arrays.

#include <cstdint>

#include <Eigen/Core>

namespace e2map
{
namespace mppi
{

/// Fast seeded generator of standard normal samples (deterministic for a given seed).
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

private:
  uint32_t next();
  uint32_t s_[4];
  Eigen::ArrayXf u1_, u2_;  ///< scratch buffers
};

}  // namespace mppi
}  // namespace e2map

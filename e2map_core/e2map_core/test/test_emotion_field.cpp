// EmotionField: Eq. 1-2 of Kim et al. 2024 (truncated Gaussian sum, w = 1 / N_val).
#include <gtest/gtest.h>

#include <e2map_core/emotion_field.hpp>

#include <cmath>
#include <random>

using e2map::CellWindow;
using e2map::EmotionConfig;
using e2map::EmotionField;
using e2map::GaussianParams;
using e2map::GridGeometry;

namespace
{
const double kPi = 3.14159265358979323846;
const double kSigmaCells = e2map::kDefaultSigma0 / 0.05;  // default sigma0 in cells: sqrt(8)

std::vector<int32_t> randomCells(const GridGeometry& g, double fraction, unsigned seed)
{
  std::mt19937 rng(seed);
  std::vector<int32_t> cells;  // mt19937's output is fixed by the standard: same cells everywhere
  for (std::size_t i = 0; i < g.size(); ++i)
    if (rng() % 10000u < static_cast<unsigned>(fraction * 10000.0))
      cells.push_back(static_cast<int32_t>(i));
  return cells;
}

double fieldSum(const EmotionField& f)
{
  double s = 0.0;
  for (float v : f.field())
    s += v;
  return s;
}
}  // namespace

TEST(EmotionField, SingleGaussianSumMatchesClosedForm)
{
  const GridGeometry g(0.05, 0.0, 0.0, 101, 101);
  EmotionField f;
  ASSERT_EQ(f.initialize(g, {static_cast<int32_t>(g.index(50, 50))}, EmotionConfig()), "");
  ASSERT_EQ(f.count(), 1u);
  EXPECT_EQ(f.initialNval(0), 1);
  EXPECT_FLOAT_EQ(f.gaussian(0).w, 1.0f);
  // Peak = 1 / (2 pi sigma^2) in cell units.
  const double peak = 1.0 / (2.0 * kPi * kSigmaCells * kSigmaCells);
  EXPECT_NEAR(f.value(50, 50), peak, 1e-8);
  EXPECT_NEAR(peak, 1.0 / (16.0 * kPi), 1e-15);  // sigma^2 = 8 cells^2: 0.0198943679
  // Truncated continuous mass inside the contour N = t: 1 - t * 2 pi sigma^2 = 0.994973;
  // the lattice sum of the truncated stencil is 0.9943758 (boundary of the disc on the lattice).
  const double closed = 1.0 - 1e-4 * 2.0 * kPi * kSigmaCells * kSigmaCells;
  EXPECT_NEAR(closed, 0.9949735, 1e-6);
  EXPECT_NEAR(fieldSum(f), 0.9943758, 2e-6);
  EXPECT_NEAR(fieldSum(f), closed, 1e-3);
  // One cell off the centre: exp(-1 / (2 sigma^2)) * peak.
  EXPECT_NEAR(f.value(51, 50), peak * std::exp(-0.5 / (kSigmaCells * kSigmaCells)), 1e-8);
  EXPECT_NEAR(f.value(50, 51), f.value(51, 50), 1e-9);

  // Practically no truncation: the lattice sum of a sampled Gaussian with sigma = 2.8 cells is 1.
  EmotionConfig wide;
  wide.threshold = 1e-12;
  ASSERT_EQ(f.initialize(g, {static_cast<int32_t>(g.index(50, 50))}, wide), "");
  EXPECT_NEAR(fieldSum(f), 1.0, 2e-6);
}

TEST(EmotionField, TruncationCounts)
{
  const GridGeometry g(0.05, 0.0, 0.0, 101, 101);
  EmotionField f;
  ASSERT_EQ(f.initialize(g, {static_cast<int32_t>(g.index(50, 50))}, EmotionConfig()), "");
  // Cells with N > 1e-4: dx^2 + dy^2 < 2 sigma^2 ln(peak / t) = 84.69 -> 261 lattice points.
  EXPECT_EQ(f.stencilSize(0), 261u);
  std::size_t nonzero = 0;
  for (float v : f.field())
    nonzero += v > 0.0f ? 1 : 0;
  EXPECT_EQ(nonzero, 261u);
  const CellWindow s = f.support(0);
  EXPECT_EQ(s.min_x, 41);
  EXPECT_EQ(s.min_y, 41);
  EXPECT_EQ(s.width(), 19);
  EXPECT_EQ(s.height(), 19);
  // (9, 2): 85 > 84.69 truncated; (9, 1): 82 kept; (9, 0) kept, (10, 0) truncated.
  EXPECT_EQ(f.gaussianValue(0, 59, 52), 0.0);
  EXPECT_GT(f.gaussianValue(0, 59, 51), 1e-4);
  EXPECT_GT(f.gaussianValue(0, 59, 50), 1e-4);
  EXPECT_EQ(f.gaussianValue(0, 60, 50), 0.0);
  EXPECT_EQ(f.value(60, 50), 0.0f);

  // Clipped at the grid border: cell (0, 0) keeps only the quarter dx, dy >= 0.
  EmotionField c;
  ASSERT_EQ(c.initialize(g, {0}, EmotionConfig()), "");
  nonzero = 0;
  for (float v : c.field())
    nonzero += v > 0.0f ? 1 : 0;
  EXPECT_EQ(nonzero,
            (261u - 1u) / 4u + 9u + 1u);  // {dx > 0, dy >= 0} (a quarter of 260) + {dx = 0, dy > 0} + centre = 75
}

TEST(EmotionField, WeightsAreOneOverNval)
{
  const GridGeometry g(0.05, 0.0, 0.0, 100, 60);
  std::vector<int32_t> cells;
  for (int x = 20; x < 50; ++x)  // a straight wall of 30 cells
    cells.push_back(static_cast<int32_t>(g.index(x, 30)));
  cells.push_back(static_cast<int32_t>(g.index(80, 30)));  // an isolated cell
  EmotionField f;
  ASSERT_EQ(f.initialize(g, cells, EmotionConfig()), "");
  ASSERT_EQ(f.count(), 31u);
  // Middle of the wall: |dx| <= 9 reach it -> 19 Gaussians; wall end: itself + 9 -> 10.
  const long mid = f.find(g.index(35, 30));
  const long end = f.find(g.index(20, 30));
  const long iso = f.find(g.index(80, 30));
  ASSERT_GE(mid, 0);
  ASSERT_GE(end, 0);
  ASSERT_GE(iso, 0);
  EXPECT_EQ(f.initialNval(mid), 19);
  EXPECT_EQ(f.initialNval(end), 10);
  EXPECT_EQ(f.initialNval(f.find(g.index(22, 30))), 12);
  EXPECT_EQ(f.initialNval(iso), 1);
  EXPECT_FLOAT_EQ(f.gaussian(mid).w, 1.0f / 19.0f);
  EXPECT_FLOAT_EQ(f.gaussian(end).w, 1.0f / 10.0f);
  EXPECT_FLOAT_EQ(f.gaussian(iso).w, 1.0f);
  EXPECT_FLOAT_EQ(f.gaussian(mid).sigma_x, static_cast<float>(e2map::kDefaultSigma0));
  EXPECT_FLOAT_EQ(f.gaussian(mid).sigma_y, static_cast<float>(e2map::kDefaultSigma0));
  EXPECT_EQ(f.find(g.index(50, 30)), -1);
}

TEST(EmotionField, WindowRecomputeEqualsFullRecompute)
{
  const GridGeometry g(0.05, -1.0, 2.0, 120, 90);
  EmotionField f;
  ASSERT_EQ(f.initialize(g, randomCells(g, 0.04, 7), EmotionConfig()), "");
  ASSERT_EQ(f.count(), 431u);  // fixed seed
  CellWindow changed;
  const std::size_t ks[] = {3, 100, 101, 250, 430};
  for (std::size_t k : ks)
  {
    GaussianParams p = f.gaussian(k);
    p.sigma_x *= 3.0f;
    p.sigma_y *= 1.5f;
    p.w *= 4.5f;
    changed = changed.merged(f.setGaussian(k, p));
  }
  const CellWindow done = f.recomputeWindow(changed);
  EXPECT_FALSE(done.empty());
  EmotionField full = f;
  full.computeFull();
  std::size_t differing = 0;
  double max_diff = 0.0;
  for (std::size_t i = 0; i < g.size(); ++i)
  {
    differing += f.field()[i] != full.field()[i] ? 1 : 0;
    max_diff = std::max(max_diff, std::abs(static_cast<double>(f.field()[i]) - full.field()[i]));
  }
  EXPECT_EQ(differing, 0u);  // same summation order: bitwise equal
  EXPECT_LE(max_diff, 1e-6);
  // The field did change somewhere inside the window.
  EmotionField fresh;
  ASSERT_EQ(fresh.initialize(g, f.cells(), EmotionConfig()), "");
  EXPECT_NE(fresh.field(), f.field());
}

TEST(EmotionField, FieldIsTheWeightedSumOfGaussians)
{
  const GridGeometry g(0.1, 0.0, 0.0, 40, 30);
  EmotionConfig cfg;
  cfg.sigma0 = 0.2;  // 2 cells
  cfg.sigma_max = 1.0;
  EmotionField f;
  ASSERT_EQ(f.initialize(g, randomCells(g, 0.05, 3), cfg), "");
  GaussianParams p = f.gaussian(2);
  p.sigma_x = 0.45f;
  p.w = 0.3f;
  f.recomputeWindow(f.setGaussian(2, p));
  for (int iy = 0; iy < g.height(); ++iy)
    for (int ix = 0; ix < g.width(); ++ix)
    {
      double e = 0.0;
      for (std::size_t k = 0; k < f.count(); ++k)
        e += f.gaussian(k).w * f.gaussianValue(k, ix, iy);
      ASSERT_NEAR(f.value(ix, iy), e, 1e-6 * std::max(1.0, e)) << ix << "," << iy;
    }
}

TEST(EmotionField, BadInputChangesNothing)
{
  const GridGeometry g(0.05, 0.0, 0.0, 50, 50);
  EmotionField f;
  ASSERT_EQ(f.initialize(g, {10, 20, 30}, EmotionConfig()), "");
  const std::vector<float> before = f.field();
  EXPECT_NE(f.initialize(g, {10, 10}, EmotionConfig()), "");                             // duplicate
  EXPECT_NE(f.initialize(g, {-1}, EmotionConfig()), "");                                 // out of range
  EXPECT_NE(f.initialize(g, {2500}, EmotionConfig()), "");                               // out of range
  EXPECT_NE(f.initialize(GridGeometry(-0.05, 0, 0, 50, 50), {1}, EmotionConfig()), "");  // resolution
  EmotionConfig bad;
  bad.sigma_max = 5.0;  // peak 1/(2 pi 100^2) = 1.6e-5 < 1e-4: would vanish
  EXPECT_NE(f.initialize(g, {1}, bad), "");
  bad = EmotionConfig();
  bad.threshold = std::nan("");
  EXPECT_NE(f.initialize(g, {1}, bad), "");
  EXPECT_NE(f.setGaussians(g, {20, 10}, {GaussianParams{0.1f, 0.1f, 1.0f}, GaussianParams{0.1f, 0.1f, 1.0f}},
                           EmotionConfig()),
            "");                                                                                    // not sorted
  EXPECT_NE(f.setGaussians(g, {10}, {GaussianParams{0.0f, 0.1f, 1.0f}}, EmotionConfig()), "");      // sigma 0
  EXPECT_NE(f.setGaussians(g, {10}, {GaussianParams{0.1f, 0.1f, -1.0f}}, EmotionConfig()), "");     // w < 0
  EXPECT_NE(f.setGaussians(g, {10, 20}, {GaussianParams{0.1f, 0.1f, 1.0f}}, EmotionConfig()), "");  // count
  EXPECT_EQ(f.field(), before);
  EXPECT_EQ(f.count(), 3u);
}

TEST(EmotionField, ResetRestoresInitialState)
{
  const GridGeometry g(0.05, 0.0, 0.0, 60, 60);
  EmotionField f;
  ASSERT_EQ(f.initialize(g, randomCells(g, 0.05, 11), EmotionConfig()), "");
  const std::vector<float> initial = f.field();
  const std::vector<GaussianParams> params = f.gaussians();
  f.recomputeWindow(f.setGaussian(5, GaussianParams{0.5f, 0.4f, 2.0f}));
  EXPECT_NE(f.field(), initial);
  f.reset();
  EXPECT_EQ(f.field(), initial);
  ASSERT_EQ(f.gaussians().size(), params.size());
  for (std::size_t k = 0; k < params.size(); ++k)
  {
    EXPECT_EQ(f.gaussian(k).sigma_x, params[k].sigma_x);
    EXPECT_EQ(f.gaussian(k).w, params[k].w);
  }
}

TEST(EmotionField, ConfigValidation)
{
  EXPECT_EQ(EmotionConfig().validate(0.05), "");
  EmotionConfig c;
  c.neighbours = -1;
  EXPECT_NE(c.validate(0.05), "");
  c = EmotionConfig();
  c.score_min = 7.0;
  EXPECT_NE(c.validate(0.05), "");
  c = EmotionConfig();
  c.temperature = 0.0;
  EXPECT_NE(c.validate(0.05), "");
  c = EmotionConfig();
  c.sigma_max = 0.1;  // < sigma0
  EXPECT_NE(c.validate(0.05), "");
  e2map::WidenRule r = e2map::WidenRule::kWeberFechner;
  EXPECT_TRUE(e2map::parseWidenRule("linear", r));
  EXPECT_EQ(r, e2map::WidenRule::kLinear);
  EXPECT_FALSE(e2map::parseWidenRule("quadratic", r));
  EXPECT_EQ(e2map::widenRuleName(r), "linear");
}

int main(int argc, char** argv)
{
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}

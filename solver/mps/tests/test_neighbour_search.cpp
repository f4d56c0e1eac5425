// Cell-list search against brute force, with particles across the periodic seam.
#include "solver/mps/neighbour_search.hpp"

#include "solver/common/error.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>
#include <utility>

using namespace rbc::mps;

namespace {
std::set<std::pair<int, int>> brute_force(const Eigen::Matrix2Xd& x, double cutoff, double length) {
  std::set<std::pair<int, int>> out;
  for (int i = 0; i < x.cols(); ++i)
    for (int j = i + 1; j < x.cols(); ++j) {
      Eigen::Vector2d d = x.col(j) - x.col(i);
      d.x() -= length * std::round(d.x() / length);
      if (d.norm() < cutoff) out.emplace(i, j);
    }
  return out;
}

Eigen::Matrix2Xd random_points_in_square(int count, double side, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, side);
  Eigen::Matrix2Xd x(2, count);
  for (int k = 0; k < count; ++k) x.col(k) = Eigen::Vector2d(u(rng), u(rng));
  return x;
}
} // namespace

TEST(NeighbourSearch, MatchesBruteForceWithPeriodicWrap) {
  std::mt19937 rng(42);
  for (double length : {10.0, 13.7, 31.0}) {
    const double cutoff = 3.1;
    std::uniform_real_distribution<double> ux(-0.5 * length, 1.5 * length);  // unwrapped x too
    std::uniform_real_distribution<double> uy(-4.0, 12.0);
    Eigen::Matrix2Xd x(2, 700);
    for (int k = 0; k < x.cols(); ++k) x.col(k) = Eigen::Vector2d(ux(rng), uy(rng));
    NeighbourSearch s(cutoff, length);
    s.rebuild(x);
    const auto expected = brute_force(x, cutoff, length);
    std::set<std::pair<int, int>> found;
    int wrapped = 0;
    for (const auto& p : s.pairs()) {
      ASSERT_LT(p.i, p.j);
      EXPECT_TRUE(found.emplace(p.i, p.j).second) << "pair listed twice";
      const Eigen::Vector2d d = s.minimum_image(x.col(p.j) - x.col(p.i));
      EXPECT_NEAR((p.r_ij_m - d).norm(), 0.0, 1e-12);
      EXPECT_NEAR(p.distance_m, d.norm(), 1e-12);
      if (std::abs(x(0, p.j) - x(0, p.i)) > cutoff) ++wrapped;
    }
    EXPECT_EQ(found, expected) << "length " << length;
    EXPECT_GT(wrapped, 0) << "test must include pairs across the seam";
    std::printf("L=%.1f: %zu pairs (%d across the periodic seam) match brute force\n", length, found.size(), wrapped);
  }
}

TEST(NeighbourSearch, CountingSortGivesTheComparisonSortOrder) {
  const Eigen::Matrix2Xd x = random_points_in_square(900, 20.0, 7);
  NeighbourSearch s(3.1, 20.0);
  s.rebuild(x);
  auto expected = s.pairs();
  const auto by_index = [](const NeighbourPair& a, const NeighbourPair& b) { return a.i != b.i ? a.i < b.i : a.j < b.j; };
  ASSERT_FALSE(std::is_sorted(expected.begin(), expected.end(), by_index)) << "the cell order must need sorting";
  std::sort(expected.begin(), expected.end(), by_index);
  auto sorted = s.pairs();
  std::vector<NeighbourPair> scratch;
  sort_pairs_by_index(sorted, static_cast<int>(x.cols()), scratch);
  ASSERT_EQ(sorted.size(), expected.size());
  for (std::size_t k = 0; k < sorted.size(); ++k) {
    ASSERT_EQ(sorted[k].i, expected[k].i) << "pair " << k;
    ASSERT_EQ(sorted[k].j, expected[k].j) << "pair " << k;
    ASSERT_EQ(sorted[k].distance_m, expected[k].distance_m) << "pair " << k;
    ASSERT_EQ(sorted[k].r_ij_m, expected[k].r_ij_m) << "pair " << k;
  }
  auto bad = s.pairs();
  EXPECT_THROW(sort_pairs_by_index(bad, 10, scratch), rbc::NumericalError);
}

TEST(NeighbourSearch, NearPairsAreTheCloserPairsInTheSameOrder) {
  const Eigen::Matrix2Xd x = random_points_in_square(900, 20.0, 21);
  NeighbourSearch s(3.1, 20.0);
  s.rebuild(x);
  EXPECT_EQ(&s.near_pairs(), &s.pairs()) << "without a near cutoff the near pairs are all pairs";
  s.set_near_cutoff(2.1);
  s.rebuild(x);
  s.rebuild(x);  // a second rebuild must replace the near list, not add to it
  std::vector<std::pair<int, int>> expected;
  for (const auto& p : s.pairs())
    if (p.distance_m < 2.1) expected.emplace_back(p.i, p.j);
  std::vector<std::pair<int, int>> near;
  for (const auto& p : s.near_pairs()) near.emplace_back(p.i, p.j);
  EXPECT_EQ(near, expected);
  EXPECT_GT(near.size(), 0u);
  EXPECT_LT(near.size(), s.pairs().size());
  const std::set<std::pair<int, int>> near_set(near.begin(), near.end());
  EXPECT_EQ(near_set, brute_force(x, 2.1, 20.0));
  EXPECT_THROW(s.set_near_cutoff(3.2), rbc::InputError);
  EXPECT_THROW(s.set_near_cutoff(0.0), rbc::InputError);
  s.set_near_cutoff(3.1);  // the full cutoff: no separate list
  s.rebuild(x);
  EXPECT_EQ(&s.near_pairs(), &s.pairs());
}

TEST(NeighbourSearch, RejectsTooShortPeriod) {
  EXPECT_THROW(NeighbourSearch(1.0, 2.5), rbc::InputError);
  EXPECT_THROW(NeighbourSearch(0.0, 10.0), rbc::InputError);
}

// The harmonic purpose field (eq. 13): no traps anywhere on mazes and rooms, symmetry, and re-solves.
#include "swirl/harmonic.hpp"

#include "grid_laplacian.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numeric>
#include <random>
#include <string>

namespace swirl {
namespace {

/// A map drawn as text, one character a cell: '#' obstacle, 'G' goal, anything else free. Row 0 is the top.
struct Map {
  std::vector<std::string> rows;
  int width() const { return static_cast<int>(rows[0].size()); }
  int height() const { return static_cast<int>(rows.size()); }
  bool wall(int x, int y) const { return rows[height() - 1 - y][x] == '#'; }
};

/// A maze by a seeded depth-first carve: corridors `w` cells wide, walls one cell thick.
Map maze(int cells_x, int cells_y, int w, unsigned seed) {
  const int W = cells_x * (w + 1) + 1, H = cells_y * (w + 1) + 1;
  Map m{std::vector<std::string>(H, std::string(W, '#'))};
  std::vector<char> seen(cells_x * cells_y, 0);
  std::mt19937 rng(seed);
  const auto open = [&](int x0, int y0, int x1, int y1) {
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) m.rows[y][x] = '.';
  };
  std::function<void(int, int)> carve = [&](int cx, int cy) {
    seen[cy * cells_x + cx] = 1;
    open(cx * (w + 1) + 1, cy * (w + 1) + 1, cx * (w + 1) + w, cy * (w + 1) + w);
    int dirs[4] = {0, 1, 2, 3};
    std::shuffle(dirs, dirs + 4, rng);
    for (int d : dirs) {
      const int nx = cx + (d == 0) - (d == 1), ny = cy + (d == 2) - (d == 3);
      if (nx < 0 || ny < 0 || nx >= cells_x || ny >= cells_y || seen[ny * cells_x + nx]) continue;
      // Knock down the wall between the two cells.
      const int x0 = std::min(cx, nx) * (w + 1) + 1, y0 = std::min(cy, ny) * (w + 1) + 1;
      if (nx != cx) open(x0 + w, y0, x0 + w, y0 + w - 1);
      else open(x0, y0 + w, x0 + w - 1, y0 + w);
      carve(nx, ny);
    }
  };
  carve(0, 0);
  m.rows[H - 2][W - 2] = 'G';
  return m;
}

/// Rooms on a grid, each joined to its neighbours by a door of `door` cells.
Map rooms(int rx, int ry, int size, int door) {
  const int W = rx * (size + 1) + 1, H = ry * (size + 1) + 1;
  Map m{std::vector<std::string>(H, std::string(W, '.'))};
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x)
      if (x % (size + 1) == 0 || y % (size + 1) == 0) m.rows[y][x] = '#';
  for (int j = 0; j < ry; ++j)
    for (int i = 0; i < rx; ++i) {
      const int x0 = i * (size + 1), y0 = j * (size + 1), mid = size / 2 - door / 2;
      if (i + 1 < rx)
        for (int d = 0; d < door; ++d) m.rows[y0 + 1 + mid + d][x0 + size + 1] = '.';
      if (j + 1 < ry && (i + j) % 2 == 0)
        for (int d = 0; d < door; ++d) m.rows[y0 + size + 1][x0 + 1 + mid + d] = '.';
    }
  m.rows[1][1] = 'G';
  return m;
}

/// A serpentine corridor `w` cells wide, `turns` lengths of `length` cells: the far end is some 150 corridor widths
/// from the goal, where u is below 1e-150 (stored as V = 1 - u it would be exactly 1 there: no direction at all).
Map serpentine(int length, int turns, int w) {
  const int W = length + 2, H = turns * (w + 1) + 1;
  Map m{std::vector<std::string>(H, std::string(W, '#'))};
  for (int t = 0; t < turns; ++t) {
    const int y0 = t * (w + 1) + 1;
    for (int y = y0; y < y0 + w; ++y)
      for (int x = 1; x <= length; ++x) m.rows[y][x] = '.';
    if (t + 1 < turns) {  // the gap to the next corridor, at alternating ends
      const int gx = t % 2 == 0 ? length - w + 1 : 1;
      for (int x = gx; x < gx + w; ++x) m.rows[y0 + w][x] = '.';
    }
  }
  m.rows[1][1] = 'G';
  return m;
}

HarmonicField fieldOf(const Map& m, ObstacleCondition condition = ObstacleCondition::Dirichlet,
                      HarmonicSolver solver = HarmonicSolver::Automatic) {
  GridSpec g;
  g.nx = m.width();
  g.ny = m.height();
  g.cell = 1.0;
  g.origin = Vec3(0, 0, -0.5);
  Vec3 goal = Vec3::Zero();
  for (int y = 0; y < m.height(); ++y)
    for (int x = 0; x < m.width(); ++x)
      if (m.rows[m.height() - 1 - y][x] == 'G') goal = Vec3(x + 0.5, y + 0.5, 0);
  HarmonicField f(g, goal, condition);
  f.setSolver(solver);
  for (int y = 0; y < m.height(); ++y)
    for (int x = 0; x < m.width(); ++x)
      if (m.wall(x, y)) f.markObstacle(Vec3(x + 0.5, y + 0.5, 0));
  f.solve();
  return f;
}

/// The no-trap property: from every free cell joined to the goal, greedy ascent on u never stalls (every cell but
/// the goal has a 4-neighbour with strictly larger u, so no minimum of V and no plateau), and u never underflows.
double expectNoTraps(const HarmonicField& f, const Map& m, const std::string& name) {
  int ix, iy, iz;
  f.cellOf(f.goal(), ix, iy, iz);
  long free_cells = 0, trapped = 0, flat = 0;
  double smallest = 1.0;
  for (int y = 0; y < m.height(); ++y)
    for (int x = 0; x < m.width(); ++x) {
      if (m.wall(x, y) || (x == ix && y == iy)) continue;
      ++free_cells;
      const double here = f.u(x, y);
      if (here <= 0.0) {
        ++flat;
        continue;
      }
      smallest = std::min(smallest, here);
      bool up = false;
      const int d[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
      for (const auto& s : d) {
        const int nx = x + s[0], ny = y + s[1];
        if (nx >= 0 && ny >= 0 && nx < m.width() && ny < m.height() && f.u(nx, ny) > here) up = true;
      }
      trapped += !up;
    }
  EXPECT_EQ(trapped, 0) << name << ": cells with no way up";
  EXPECT_EQ(flat, 0) << name << ": free cells where u underflowed to 0";
  EXPECT_GT(free_cells, 100) << name;
  std::printf("%s: %ld free cells, smallest u %.3g\n", name.c_str(), free_cells, smallest);
  return smallest;
}

/// Follows direction() from many free points; each must reach the goal's cell without entering an obstacle.
void expectDescentReachesTheGoal(const HarmonicField& f, const Map& m, const std::string& name, int starts) {
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> px(0, m.width() - 1), py(0, m.height() - 1);
  int gx, gy, gz;
  f.cellOf(f.goal(), gx, gy, gz);
  int tried = 0, reached = 0;
  while (tried < starts) {
    const int x = px(rng), y = py(rng);
    if (m.wall(x, y)) continue;
    ++tried;
    Vec3 p(x + 0.5, y + 0.5, 0);
    bool hit = false;
    for (int step = 0; step < 200 * (m.width() + m.height()); ++step) {
      int cx, cy, cz;
      f.cellOf(p, cx, cy, cz);
      if (m.wall(cx, cy)) hit = true;
      if (hit || (cx == gx && cy == gy)) break;
      p += 0.25 * f.direction(p);
    }
    int cx, cy, cz;
    f.cellOf(p, cx, cy, cz);
    reached += !hit && cx == gx && cy == gy;
  }
  EXPECT_EQ(reached, tried) << name << ": descents that reached the goal";
}

TEST(Harmonic, NoTrapsInAMaze) {
  const Map m = maze(12, 12, 3, 5);
  const HarmonicField f = fieldOf(m);
  expectNoTraps(f, m, "maze 12x12, corridors 3 wide");
  expectDescentReachesTheGoal(f, m, "maze", 60);
}

TEST(Harmonic, NoTrapsInRoomsWithDoors) {
  const Map m = rooms(5, 4, 12, 2);
  const HarmonicField f = fieldOf(m);
  expectNoTraps(f, m, "rooms 5x4 with doors");
  expectDescentReachesTheGoal(f, m, "rooms", 60);
}

TEST(Harmonic, NoTrapsAlongALongCorridorWhereUIsTiny) {
  const Map m = serpentine(60, 12, 4);
  const HarmonicField f = fieldOf(m);
  // The far end: tiny, yet positive and ordered.
  EXPECT_LT(expectNoTraps(f, m, "serpentine 62x61, corridor 4 wide"), 1e-100);
  expectDescentReachesTheGoal(f, m, "serpentine", 10);
}

TEST(Harmonic, NoTrapsWithNeumannObstacles) {
  // Reflecting walls inside, and an open outer edge where V = 1 (with every boundary reflecting, V is constant).
  Map m = rooms(4, 3, 10, 2);
  for (auto& row : m.rows) row.front() = row.back() = '.';
  for (char& c : m.rows.front()) c = '.';
  for (char& c : m.rows.back()) c = '.';
  const HarmonicField f = fieldOf(m, ObstacleCondition::Neumann);
  expectNoTraps(f, m, "rooms, Neumann");
  expectDescentReachesTheGoal(f, m, "rooms, Neumann", 40);
}

TEST(Harmonic, ASymmetricMapGivesASymmetricField) {
  Map m{std::vector<std::string>(21, std::string(21, '.'))};
  m.rows[10][10] = 'G';
  for (int k = 4; k < 17; ++k) m.rows[4][k] = m.rows[k][4] = '#';  // symmetric about the diagonal
  const HarmonicField f = fieldOf(m);
  for (int y = 0; y < 21; ++y)
    for (int x = 0; x < 21; ++x) EXPECT_NEAR(f.u(x, y), f.u(20 - y, 20 - x), 1e-13 * f.u(x, y));  // rows and columns swap
  EXPECT_DOUBLE_EQ(f.u(10, 10), 1.0);
  EXPECT_EQ(f.u(4, 10), 0.0);
}

TEST(Harmonic, ReSolvingAfterADiscoveryMatchesAFreshSolve) {
  Map m = rooms(3, 3, 10, 2);
  HarmonicField f = fieldOf(m);
  const int before = f.solves();
  // Discover a few new boundary cells, as a sensing ring would.
  for (int x = 15; x < 19; ++x) {
    m.rows[m.height() - 1 - 5][x] = '#';
    EXPECT_TRUE(f.markObstacle(Vec3(x + 0.5, 5.5, 0)));
  }
  EXPECT_FALSE(f.markObstacle(Vec3(15.5, 5.5, 0)));  // known already: Q_i stays 0
  f.solve();
  EXPECT_EQ(f.solves(), before + 1);
  const HarmonicField fresh = fieldOf(m);
  for (int y = 0; y < m.height(); ++y)
    for (int x = 0; x < m.width(); ++x) EXPECT_NEAR(f.u(x, y), fresh.u(x, y), 1e-13 * std::max(1e-300, fresh.u(x, y)));
}

TEST(Harmonic, ReadsInAnyOrderAfterAReSolveGiveTheSameValues) {
  // After a direct solve the field is back-substituted as it is read, a tree path at a time. Whatever the order of
  // the reads, and whatever was read before the re-solve, the values must be those of a twin field with the same
  // history read in cell order (to the bit), and a fresh solve's (to rounding).
  Map m = maze(6, 6, 3, 7);
  HarmonicField f = fieldOf(m, ObstacleCondition::Dirichlet, HarmonicSolver::Direct);
  HarmonicField twin = fieldOf(m, ObstacleCondition::Dirichlet, HarmonicSolver::Direct);
  double before = 0.0;
  for (int y = 0; y < m.height(); ++y)
    for (int x = 0; x < m.width(); ++x) before += f.u(x, y);  // every entry of the first solve is read
  int added = 0;
  for (int y = 1; y + 1 < m.height() && added < 3; ++y)  // close a corridor in the middle of the maze
    if (!m.wall(m.width() / 2, y) && m.rows[m.height() - 1 - y][m.width() / 2] != 'G') {
      m.rows[m.height() - 1 - y][m.width() / 2] = '#';
      added += f.markObstacle(Vec3(m.width() / 2 + 0.5, y + 0.5, 0));
      twin.markObstacle(Vec3(m.width() / 2 + 0.5, y + 0.5, 0));
    }
  ASSERT_EQ(added, 3);
  f.solve();
  twin.solve();
  std::vector<double> in_order;
  for (int y = 0; y < m.height(); ++y)
    for (int x = 0; x < m.width(); ++x) in_order.push_back(twin.u(x, y));
  std::vector<int> cells(in_order.size());
  std::iota(cells.begin(), cells.end(), 0);
  std::shuffle(cells.begin(), cells.end(), std::mt19937(3));
  const HarmonicField fresh = fieldOf(m, ObstacleCondition::Dirichlet, HarmonicSolver::Direct);
  long differ = 0, far_from_fresh = 0;
  double after = 0.0;
  for (const int c : cells) {
    const int x = c % m.width(), y = c / m.width();
    const double u = f.u(x, y);
    differ += u != in_order[c];
    far_from_fresh += std::abs(u - fresh.u(x, y)) > 1e-13 * std::max(1e-300, fresh.u(x, y));
    after += u;
  }
  EXPECT_EQ(differ, 0);
  EXPECT_EQ(far_from_fresh, 0);
  EXPECT_NE(after, before) << "the discovery changed the field";
}

TEST(Harmonic, ReSolvingMatchesAFreshSolveWithNeumannObstaclesAndIn3D) {
  // With Neumann obstacles a discovery also changes its neighbours' diagonals; in 3-D it has six neighbours. Both
  // go through the partial refactorization, which must still equal a fresh factorization.
  Map m = rooms(3, 3, 10, 2);
  HarmonicField f = fieldOf(m, ObstacleCondition::Neumann);
  for (int x = 15; x < 19; ++x) {
    m.rows[m.height() - 1 - 5][x] = '#';
    EXPECT_TRUE(f.markObstacle(Vec3(x + 0.5, 5.5, 0)));
  }
  f.solve();
  const HarmonicField fresh = fieldOf(m, ObstacleCondition::Neumann);
  long differ = 0;
  for (int y = 0; y < m.height(); ++y)
    for (int x = 0; x < m.width(); ++x) differ += std::abs(f.u(x, y) - fresh.u(x, y)) > 1e-12 * std::max(1e-300, fresh.u(x, y));
  EXPECT_EQ(differ, 0) << "Neumann";

  const GridSpec g = GridSpec::over(Vec3(-4, -4, -4), Vec3(4, 4, 4), 0.5, 3);
  const std::vector<Obstacle> boxes = {Box{Vec3(-2, -4, -4), Vec3(0, 2, 4)}};
  const std::vector<Obstacle> more = {Box{Vec3(-2, -4, -4), Vec3(0, 2, 4)}, Box{Vec3(1, -1, -1), Vec3(2, 1, 1)}};
  HarmonicField staged(g, Vec3(3, 3, 3)), whole(g, Vec3(3, 3, 3));
  staged.markObstacles(boxes);
  staged.solve();
  EXPECT_GT(staged.markObstacles(more), 0);
  staged.solve();
  whole.markObstacles(more);
  whole.solve();
  differ = 0;
  for (int z = 0; z < g.nz; ++z)
    for (int y = 0; y < g.ny; ++y)
      for (int x = 0; x < g.nx; ++x)
        differ += std::abs(staged.u(x, y, z) - whole.u(x, y, z)) > 1e-12 * std::max(1e-300, whole.u(x, y, z));
  EXPECT_EQ(differ, 0) << "3-D";
}

TEST(Harmonic, AnUnknownMapDiscoveredInStagesMatchesAFreshSolveAtEveryStage) {
  // The unknown-map mode: the first solve sees no walls. Then the walls arrive in three stages: a few cells (the
  // pattern is kept, the pinned cells decoupled), then most of them (a fresh analysis), then a wall that cuts a
  // room off (u = 0 there). After each stage the field must equal a fresh solve of what is known.
  const Map full = rooms(3, 3, 10, 2);
  Map known{std::vector<std::string>(full.rows.size(), std::string(full.rows[0].size(), '.'))};
  for (int y = 0; y < full.height(); ++y)
    for (int x = 0; x < full.width(); ++x)
      if (full.rows[y][x] == 'G') known.rows[y][x] = 'G';
  HarmonicField f = fieldOf(known);
  const auto reveal = [&](int count) {
    int added = 0;
    for (int y = 0; y < full.height() && added < count; ++y)
      for (int x = 0; x < full.width() && added < count; ++x)
        if (full.wall(x, y) && !known.wall(x, y)) {
          known.rows[known.height() - 1 - y][x] = '#';
          EXPECT_TRUE(f.markObstacle(Vec3(x + 0.5, y + 0.5, 0)));
          ++added;
        }
    return added;
  };
  const auto expectFresh = [&](const std::string& stage) {
    f.solve();
    const HarmonicField fresh = fieldOf(known);
    long differ = 0;
    for (int y = 0; y < known.height(); ++y)
      for (int x = 0; x < known.width(); ++x)
        differ += std::abs(f.u(x, y) - fresh.u(x, y)) > 1e-12 * std::max(1e-300, fresh.u(x, y));
    EXPECT_EQ(differ, 0) << stage;
  };
  EXPECT_EQ(reveal(5), 5);
  expectFresh("five cells");
  EXPECT_GT(reveal(100000), 100);
  expectFresh("every wall");
  // Close the doors of the room at the top right: it is cut off from the goal.
  const int right = known.width() - 1, top = known.height() - 1;
  for (int y = 0; y <= top; ++y)
    for (int x = 0; x <= right; ++x)
      if (!known.wall(x, y) && (x == right - 11 || y == top - 11) && x >= right - 11 && y >= top - 11) {
        known.rows[known.height() - 1 - y][x] = '#';
        f.markObstacle(Vec3(x + 0.5, y + 0.5, 0));
      }
  expectFresh("a room cut off");
  EXPECT_EQ(f.u(right - 5, top - 5), 0.0) << "no path joins the cut-off room to the goal";
  EXPECT_GT(f.u(5, 5), 0.0);
}

TEST(Harmonic, ThreeDGridHasNoTrapsAroundBoxes) {
  GridSpec g = GridSpec::over(Vec3(-6, -6, -6), Vec3(6, 6, 6), 0.5, 3);
  HarmonicField f(g, Vec3(5, 5, 5));
  std::vector<Obstacle> boxes = {Box{Vec3(-2, -6, -6), Vec3(0, 3, 6)}, Box{Vec3(2, -3, -6), Vec3(4, 6, 6)}};
  EXPECT_GT(f.markObstacles(boxes), 0);
  f.solve();
  long trapped = 0, cells = 0;
  for (int z = 0; z < g.nz; ++z)
    for (int y = 0; y < g.ny; ++y)
      for (int x = 0; x < g.nx; ++x) {
        if (f.isObstacle(x, y, z) || f.u(x, y, z) == 1.0) continue;
        ++cells;
        bool up = false;
        const int d[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
        for (const auto& s : d) {
          const int nx = x + s[0], ny = y + s[1], nz = z + s[2];
          if (nx >= 0 && ny >= 0 && nz >= 0 && nx < g.nx && ny < g.ny && nz < g.nz && f.u(nx, ny, nz) > f.u(x, y, z))
            up = true;
        }
        trapped += !up || f.u(x, y, z) <= 0.0;
      }
  EXPECT_GT(cells, 5000);
  EXPECT_EQ(trapped, 0);
  // Trilinear descent from the far corner gets around both boxes.
  Vec3 p(-5.5, -5.5, 0.0);
  for (int k = 0; k < 4000 && (p - f.goal()).norm() > 0.5; ++k) p += 0.05 * f.direction(p);
  EXPECT_LT((p - f.goal()).norm(), 0.5);
}

}  // namespace
}  // namespace swirl

namespace swirl {
namespace {

/// Cells where two fields differ by more than `tolerance` of the second one's value.
long cellsThatDiffer(const HarmonicField& a, const HarmonicField& b, double tolerance) {
  const GridSpec& g = b.grid();
  long differ = 0;
  for (int z = 0; z < g.nz; ++z)
    for (int y = 0; y < g.ny; ++y)
      for (int x = 0; x < g.nx; ++x)
        differ += std::abs(a.u(x, y, z) - b.u(x, y, z)) > tolerance * std::max(1e-300, b.u(x, y, z));
  return differ;
}

/// An open square, `n` cells a side, with the goal near a corner and a few boxes.
Map openSquare(int n, bool boxes) {
  Map m{std::vector<std::string>(n, std::string(n, '.'))};
  if (boxes)
    for (int b = 0; b < 4; ++b)
      for (int y = 20 + 25 * b; y < 30 + 25 * b && y < n; ++y)
        for (int x = 30; x < 36; ++x) m.rows[y][x] = '#';
  m.rows[3][n - 4] = 'G';
  return m;
}

TEST(HarmonicMultigrid, MatchesTheDirectSolveRelativelyInOpenSpaceWithBothConditions) {
  // 129^2 is coarsened three times before the direct coarsest solve, so the whole hierarchy is used.
  for (const ObstacleCondition condition : {ObstacleCondition::Dirichlet, ObstacleCondition::Neumann}) {
    const Map m = openSquare(129, true);
    const HarmonicField mg = fieldOf(m, condition, HarmonicSolver::Multigrid);
    const HarmonicField direct = fieldOf(m, condition, HarmonicSolver::Direct);
    ASSERT_EQ(mg.lastSolver(), HarmonicSolver::Multigrid) << "it must not have fallen back";
    EXPECT_EQ(direct.lastSolver(), HarmonicSolver::Direct);
    EXPECT_EQ(cellsThatDiffer(mg, direct, 1e-9), 0);
    expectNoTraps(mg, m, "multigrid, open square");
  }
}

TEST(HarmonicMultigrid, PeelingKeepsUAccurateRelativeToItsOwnSizeBelow1e100) {
  // The serpentine: one multigrid solve is accurate only to about 1e-12 of max u, so alone it would leave most of
  // the corridor trapped (and the field would fall back to the direct solve). Each peel solves the cells left below
  // 1e-8 of its largest u again, with the kept cells as data.
  const Map m = serpentine(100, 12, 6);  // 7,200 free cells: the first peels are multigrid, the small last ones LDL'
  const HarmonicField mg = fieldOf(m, ObstacleCondition::Dirichlet, HarmonicSolver::Multigrid);
  ASSERT_EQ(mg.lastSolver(), HarmonicSolver::Multigrid) << "it fell back to the direct solve";
  EXPECT_GT(mg.lastPeels(), 10);
  EXPECT_LT(expectNoTraps(mg, m, "multigrid, serpentine"), 1e-100);
  const HarmonicField direct = fieldOf(m, ObstacleCondition::Dirichlet, HarmonicSolver::Direct);
  EXPECT_EQ(cellsThatDiffer(mg, direct, 1e-5), 0);
}

TEST(HarmonicMultigrid, ReSolvesAfterADiscoveryAndIn3D) {
  Map m = openSquare(129, false);
  HarmonicField f = fieldOf(m, ObstacleCondition::Dirichlet, HarmonicSolver::Multigrid);
  for (int x = 40; x < 90; ++x) {  // a wall discovered across the middle, with a gap
    if (x > 60 && x < 66) continue;
    m.rows[m.height() - 1 - 64][x] = '#';
    EXPECT_TRUE(f.markObstacle(Vec3(x + 0.5, 64.5, 0)));
  }
  f.solve();
  EXPECT_EQ(f.lastSolver(), HarmonicSolver::Multigrid);
  EXPECT_EQ(cellsThatDiffer(f, fieldOf(m, ObstacleCondition::Dirichlet, HarmonicSolver::Direct), 1e-9), 0);

  const GridSpec g = GridSpec::over(Vec3(-8, -8, -8), Vec3(8, 8, 8), 0.5, 3);  // 32^3
  const std::vector<Obstacle> boxes = {Box{Vec3(-3, -8, -8), Vec3(-1, 4, 8)}, Box{Vec3(2, -4, -8), Vec3(4, 8, 8)}};
  HarmonicField mg(g, Vec3(7, 7, 7)), direct(g, Vec3(7, 7, 7));
  mg.setSolver(HarmonicSolver::Multigrid);
  direct.setSolver(HarmonicSolver::Direct);
  mg.markObstacles(boxes);
  direct.markObstacles(boxes);
  mg.solve();
  direct.solve();
  EXPECT_EQ(mg.lastSolver(), HarmonicSolver::Multigrid);
  EXPECT_EQ(cellsThatDiffer(mg, direct, 1e-9), 0) << "3-D";
}

TEST(HarmonicMultigrid, AutomaticTakesMultigridInLargeOpenSpaceAndTheDirectSolveAmongRooms) {
  // 300^2: large enough for multigrid. With no walls the factor would hold about 35 nonzeros per unknown; with
  // rooms, about 12.
  HarmonicField open = fieldOf(openSquare(300, false));
  EXPECT_EQ(open.lastSolver(), HarmonicSolver::Multigrid);
  const HarmonicField rooms_field = fieldOf(rooms(10, 10, 29, 4));
  EXPECT_EQ(rooms_field.lastSolver(), HarmonicSolver::Direct);
  // A 3-D map of 20,000 free cells or more goes to multigrid.
  const GridSpec g = GridSpec::over(Vec3(-8, -8, -8), Vec3(8, 8, 8), 0.5, 3);
  HarmonicField space(g, Vec3(7, 7, 7));
  space.solve();
  EXPECT_EQ(space.lastSolver(), HarmonicSolver::Multigrid);
}

/// The largest residual of the discrete Laplace equation over the free cells joined to the goal (the goal cell
/// aside), each relative to the largest u among the cell and its face neighbours: at every such cell, the sum over
/// its faces of (u_neighbour - u_cell) is zero, where a face on the outer boundary, or (Dirichlet) on an obstacle,
/// has u = 0 and (Neumann) a face on an obstacle is left out. 2-D maps.
double largestRelativeResidual(const HarmonicField& f, const Map& m, ObstacleCondition condition) {
  int gx, gy, gz;
  f.cellOf(f.goal(), gx, gy, gz);
  double worst = 0.0;
  for (int y = 0; y < m.height(); ++y)
    for (int x = 0; x < m.width(); ++x) {
      if (m.wall(x, y) || (x == gx && y == gy)) continue;
      const double here = f.u(x, y);
      if (here <= 0.0) continue;
      double sum = 0.0, scale = here;
      const int d[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
      for (const auto& s : d) {
        const int nx = x + s[0], ny = y + s[1];
        const bool outside = nx < 0 || ny < 0 || nx >= m.width() || ny >= m.height();
        if (!outside && m.wall(nx, ny) && condition == ObstacleCondition::Neumann) continue;
        const double there = outside || m.wall(nx, ny) ? 0.0 : f.u(nx, ny);
        sum += there - here;
        scale = std::max(scale, there);
      }
      worst = std::max(worst, std::abs(sum) / scale);
    }
  return worst;
}

TEST(Harmonic, TheDiscreteLaplacianVanishesAtEveryFreeCellRelativeToUsOwnSize) {
  // u spans 1 to below 1e-150 along the serpentine: a residual relative to max u would say nothing there.
  const std::vector<std::pair<std::string, Map>> maps = {
      {"maze", maze(12, 12, 3, 7)}, {"rooms", rooms(4, 4, 15, 3)}, {"serpentine", serpentine(60, 12, 4)}};
  for (const auto& [name, map] : maps)
    for (ObstacleCondition condition : {ObstacleCondition::Dirichlet, ObstacleCondition::Neumann}) {
      const HarmonicField f = fieldOf(map, condition, HarmonicSolver::Direct);
      const double worst = largestRelativeResidual(f, map, condition);
      EXPECT_LT(worst, 1e-10) << name << (condition == ObstacleCondition::Neumann ? ", Neumann" : ", Dirichlet");
      std::printf("%s (%s): largest relative residual %.2g\n", name.c_str(),
                  condition == ObstacleCondition::Neumann ? "Neumann" : "Dirichlet", worst);
    }
  // Multigrid is accurate relative to u's own size only to its peeling tolerance.
  const Map open = openSquare(300, false);
  const HarmonicField mg = fieldOf(open, ObstacleCondition::Dirichlet, HarmonicSolver::Multigrid);
  ASSERT_EQ(mg.lastSolver(), HarmonicSolver::Multigrid);
  EXPECT_LT(largestRelativeResidual(mg, open, ObstacleCondition::Dirichlet), 1e-6) << "multigrid, open square";
}

TEST(Harmonic, BetweenConcentricBoundariesItIsTheLogarithm) {
  // The goal cell at the centre of a disc of radius R cells whose outside is obstacle. On the 5-point lattice the
  // field of a point source is the lattice Green's function, ln r + gamma + (3/2) ln 2 (over 2 pi) up to O(1/r^2),
  // so the goal cell acts as a circle of radius r0 = exp(-gamma) / (2 sqrt 2) cells, and u = ln(R/r) / ln(R/r0)
  // between the two circles. The disc's staircase edge moves R by a fraction of a cell.
  const int R = 100, n = 2 * R + 1;
  Map disc{std::vector<std::string>(n, std::string(n, '.'))};
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x)
      if (std::hypot(x - R, y - R) > R) disc.rows[y][x] = '#';
  disc.rows[R][R] = 'G';
  const HarmonicField f = fieldOf(disc, ObstacleCondition::Dirichlet, HarmonicSolver::Direct);
  const double r0 = std::exp(-0.5772156649015329) / (2.0 * std::sqrt(2.0));
  double worst = 0.0;
  int compared = 0;
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const double r = std::hypot(x - R, y - R);
      if (r < 5.0 || r > R - 5.0) continue;
      worst = std::max(worst, std::abs(f.u(x, y) - std::log(R / r) / std::log(R / r0)));
      ++compared;
    }
  EXPECT_GT(compared, 20000);
  EXPECT_LT(worst, 2e-3) << "largest difference from ln(R/r) / ln(R/r0)";
  std::printf("concentric boundaries: %d cells, largest difference from the closed form %.2g\n", compared, worst);
}

}  // namespace
}  // namespace swirl

namespace swirl {
namespace {

/// Both solvers against the reference path (the matrix assembled once, Eigen's SimplicialLDLT) on small maps, with
/// both obstacle conditions, wherever u is not too small for the reference's absolute accuracy.
TEST(Harmonic, BothSolversMatchTheReferencePath) {
  for (const auto& [name, m] : {std::pair{"maze", maze(6, 6, 2, 3)}, std::pair{"rooms", rooms(3, 3, 8, 2)}}) {
    for (const ObstacleCondition condition : {ObstacleCondition::Dirichlet, ObstacleCondition::Neumann}) {
      const HarmonicField direct = fieldOf(m, condition, HarmonicSolver::Direct);
      const HarmonicField multigrid = fieldOf(m, condition, HarmonicSolver::Multigrid);
      std::vector<std::uint8_t> obstacle(static_cast<std::size_t>(direct.grid().cells()), 0);
      for (int y = 0; y < m.height(); ++y)
        for (int x = 0; x < m.width(); ++x) obstacle[direct.index(x, y, 0)] = direct.isObstacle(x, y);
      int gx, gy, gz;
      direct.cellOf(direct.goal(), gx, gy, gz);
      const std::vector<double> reference =
          detail::referenceField({direct.grid(), obstacle, direct.index(gx, gy, gz), condition});
      int compared = 0;
      for (int y = 0; y < m.height(); ++y)
        for (int x = 0; x < m.width(); ++x) {
          const double r = reference[direct.index(x, y, 0)];
          if (r < 1e-9) continue;
          ++compared;
          EXPECT_NEAR(direct.u(x, y), r, 1e-9 * r) << name << " direct at " << x << ", " << y;
          EXPECT_NEAR(multigrid.u(x, y), r, 1e-6 * r) << name << " multigrid at " << x << ", " << y;
        }
      EXPECT_GT(compared, 50) << name;
    }
  }
}

}  // namespace
}  // namespace swirl

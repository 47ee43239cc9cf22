#include "structured_maps.hpp"

#include <algorithm>
#include <numeric>
#include <vector>

namespace qplan::plugins {

namespace {

int drawIn(Rng& rng, IntRange range) {
  return rng.uniformInt(range.min, range.max);
}

void fill(GridMap& map, bool occupied) {
  for (int y = 0; y < map.height(); ++y)
    for (int x = 0; x < map.width(); ++x) map.setOccupied(x, y, occupied);
}

/// Wall positions across an extent of `size` cells: rooms of room_size cells
/// between walls one cell thick; the last room takes what is left (at least
/// room_size.min cells, or the whole extent when it holds no wall).
std::vector<int> wallPositions(int size, IntRange room_size, Rng& rng) {
  std::vector<int> walls;
  int last = -1;  // the wall before the first room lies outside the map
  for (;;) {
    const int next = last + drawIn(rng, room_size) + 1;
    if (next > size - 1 - room_size.min) break;
    walls.push_back(next);
    last = next;
  }
  return walls;
}

/// [first, last] cells of room k between the walls.
std::pair<int, int> roomSpan(const std::vector<int>& walls, int size, std::size_t k) {
  const int first = k == 0 ? 0 : walls[k - 1] + 1;
  const int last = k == walls.size() ? size - 1 : walls[k] - 1;
  return {first, last};
}

int findRoot(std::vector<int>& parent, int i) {
  while (parent[static_cast<std::size_t>(i)] != i) {
    parent[static_cast<std::size_t>(i)] =
        parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(i)])];
    i = parent[static_cast<std::size_t>(i)];
  }
  return i;
}

}  // namespace

void buildRooms(GridMap& map, const RoomsConfig& config, Rng& rng) {
  fill(map, false);
  const std::vector<int> walls_x = wallPositions(map.width(), config.room_size, rng);
  const std::vector<int> walls_y = wallPositions(map.height(), config.room_size, rng);
  for (int x : walls_x)
    for (int y = 0; y < map.height(); ++y) map.setOccupied(x, y, true);
  for (int y : walls_y)
    for (int x = 0; x < map.width(); ++x) map.setOccupied(x, y, true);
  const int rooms_x = static_cast<int>(walls_x.size()) + 1;
  const int rooms_y = static_cast<int>(walls_y.size()) + 1;
  // The wall segments between neighbouring rooms: (room, neighbour, vertical wall?).
  struct Segment {
    int a, b;
    bool vertical;
  };
  std::vector<Segment> segments;
  for (int j = 0; j < rooms_y; ++j)
    for (int i = 0; i < rooms_x; ++i) {
      const int room = j * rooms_x + i;
      if (i + 1 < rooms_x) segments.push_back({room, room + 1, true});
      if (j + 1 < rooms_y) segments.push_back({room, room + rooms_x, false});
    }
  for (std::size_t k = segments.size(); k > 1; --k)  // Fisher-Yates: a random spanning tree
    std::swap(segments[k - 1], segments[rng.uniformIndex(k)]);
  std::vector<int> parent(static_cast<std::size_t>(rooms_x * rooms_y));
  std::iota(parent.begin(), parent.end(), 0);
  for (const Segment& s : segments) {
    const int ra = findRoot(parent, s.a), rb = findRoot(parent, s.b);
    const bool tree_edge = ra != rb;
    if (tree_edge) parent[static_cast<std::size_t>(ra)] = rb;
    if (!tree_edge && !rng.bernoulli(config.extra_door_probability)) continue;
    const auto ai = static_cast<std::size_t>(s.a % rooms_x);
    const auto aj = static_cast<std::size_t>(s.a / rooms_x);
    // The wall cell line and the span of the segment along it.
    const int wall = s.vertical ? walls_x[ai] : walls_y[aj];
    const auto [first, last] =
        s.vertical ? roomSpan(walls_y, map.height(), aj) : roomSpan(walls_x, map.width(), ai);
    const int length = last - first + 1;
    const int width = std::min(drawIn(rng, config.door_width), length);
    const int offset = first + rng.uniformInt(0, length - width);
    for (int c = offset; c < offset + width; ++c)
      s.vertical ? map.setOccupied(wall, c, false) : map.setOccupied(c, wall, false);
  }
}

void buildMaze(GridMap& map, const MazeConfig& config, Rng& rng) {
  fill(map, true);
  const int width = drawIn(rng, config.corridor_width);
  const int period = width + 1;
  const int cells_x = std::max(1, (map.width() - 1) / period);
  const int cells_y = std::max(1, (map.height() - 1) / period);
  // Passage cell (i, j) covers x in [1 + i*period, i*period + width], likewise y.
  auto carveBlock = [&](int x0, int y0, int w, int h) {
    for (int y = y0; y < y0 + h; ++y)
      for (int x = x0; x < x0 + w; ++x)
        if (map.inBounds(x, y)) map.setOccupied(x, y, false);
  };
  for (int j = 0; j < cells_y; ++j)
    for (int i = 0; i < cells_x; ++i) carveBlock(1 + i * period, 1 + j * period, width, width);
  // Walls between (i, j) and its east / north neighbour.
  auto openEast = [&](int i, int j) { carveBlock((i + 1) * period, 1 + j * period, 1, width); };
  auto openNorth = [&](int i, int j) { carveBlock(1 + i * period, (j + 1) * period, width, 1); };
  const auto cells = static_cast<std::size_t>(cells_x * cells_y);
  std::vector<std::uint8_t> visited(cells, 0);
  std::vector<std::uint8_t> open_east(cells, 0), open_north(cells, 0);
  std::vector<int> stack{static_cast<int>(rng.uniformIndex(cells))};
  visited[static_cast<std::size_t>(stack.back())] = 1;
  while (!stack.empty()) {
    const int c = stack.back();
    const int i = c % cells_x, j = c / cells_x;
    int candidates[4];
    int count = 0;
    if (i + 1 < cells_x && !visited[static_cast<std::size_t>(c + 1)]) candidates[count++] = c + 1;
    if (i > 0 && !visited[static_cast<std::size_t>(c - 1)]) candidates[count++] = c - 1;
    if (j + 1 < cells_y && !visited[static_cast<std::size_t>(c + cells_x)])
      candidates[count++] = c + cells_x;
    if (j > 0 && !visited[static_cast<std::size_t>(c - cells_x)]) candidates[count++] = c - cells_x;
    if (count == 0) {
      stack.pop_back();
      continue;
    }
    const int n = candidates[rng.uniformIndex(static_cast<std::uint64_t>(count))];
    if (n == c + 1) open_east[static_cast<std::size_t>(c)] = 1;
    if (n == c - 1) open_east[static_cast<std::size_t>(n)] = 1;
    if (n == c + cells_x) open_north[static_cast<std::size_t>(c)] = 1;
    if (n == c - cells_x) open_north[static_cast<std::size_t>(n)] = 1;
    visited[static_cast<std::size_t>(n)] = 1;
    stack.push_back(n);
  }
  for (int j = 0; j < cells_y; ++j)
    for (int i = 0; i < cells_x; ++i) {
      const auto c = static_cast<std::size_t>(j * cells_x + i);
      if (i + 1 < cells_x && (open_east[c] || rng.bernoulli(config.loop_probability)))
        openEast(i, j);
      if (j + 1 < cells_y && (open_north[c] || rng.bernoulli(config.loop_probability)))
        openNorth(i, j);
    }
}

void buildCorridors(GridMap& map, const CorridorsConfig& config, Rng& rng) {
  fill(map, true);
  const int count = drawIn(rng, config.corridor_count);
  std::vector<GridCell> carved;
  for (int k = 0; k < count; ++k) {
    GridCell from;
    int dx = 0, dy = 0;
    if (k == 0) {
      const bool horizontal = rng.bernoulli(0.5);
      from = horizontal ? GridCell{0, rng.uniformInt(map.height() / 3, 2 * map.height() / 3)}
                        : GridCell{rng.uniformInt(map.width() / 3, 2 * map.width() / 3), 0};
      (horizontal ? dx : dy) = 1;
    } else {
      from = carved[rng.uniformIndex(carved.size())];
      const int direction = rng.uniformInt(0, 3);
      dx = direction == 0 ? 1 : direction == 1 ? -1 : 0;
      dy = direction == 2 ? 1 : direction == 3 ? -1 : 0;
    }
    // The first corridor crosses the whole map.
    const int length =
        k == 0 ? std::max(map.width(), map.height()) : drawIn(rng, config.corridor_length);
    const int width = drawIn(rng, config.corridor_width);
    for (int s = 0; s < length; ++s)
      for (int w = 0; w < width; ++w) {
        // Across the corridor: +y for horizontal ones, +x for vertical ones.
        const int x = from.x + s * dx + (dx != 0 ? 0 : w);
        const int y = from.y + s * dy + (dy != 0 ? 0 : w);
        if (!map.inBounds(x, y) || !map.occupied(x, y)) continue;
        map.setOccupied(x, y, false);
        carved.push_back({x, y});
      }
  }
}

}  // namespace qplan::plugins

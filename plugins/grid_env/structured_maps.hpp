#pragma once
// Structured maps of grid_env (not in the paper; plugins/grid_env/README.md,
// "Structured maps"): rooms with doors, corridor networks and
// mazes, each a pure function of an Rng. They place walls only; start, goal
// and the reachability check are TaskGenerator's.
//
// Frames and units: lattice cells of GridMap; every range is inclusive and in
// cells. Outside the map counts as occupied, so no map needs a border wall.
#include "qplan/grid/grid_map.hpp"
#include "qplan/rng.hpp"

namespace qplan::plugins {

/// An inclusive integer range drawn uniformly (cells unless stated).
struct IntRange {
  int min = 0;
  int max = 0;
};

/// Rooms: rectangular rooms of room_size free cells per side, separated by
/// walls one cell thick that span the map; every wall segment between two
/// neighbouring rooms of a random spanning tree gets a door of door_width
/// cells (at most the segment), the other segments one with probability
/// extra_door_probability. Like MovingAI's room-32-32-4 (3x3 rooms, 1-cell doors).
struct RoomsConfig {
  IntRange room_size{3, 6};
  IntRange door_width{1, 2};
  double extra_door_probability = 0.3;
};

/// Mazes: a perfect maze (randomised depth-first search) of passages
/// corridor_width cells wide (one width per map) between walls one cell
/// thick, starting at cell (1, 1); each remaining wall between two
/// neighbouring passages is removed with probability loop_probability. Like
/// MovingAI's maze-32-32-2 (2-cell passages). Cells right of or above the
/// last whole passage stay walls.
struct MazeConfig {
  IntRange corridor_width{1, 3};
  double loop_probability = 0.1;
};

/// Corridors: an occupied map carved by corridor_count axis-aligned
/// corridors of corridor_width cells (one width per corridor) and length
/// corridor_length (clipped at the map); the first runs through the map's
/// middle third, every later one starts on a cell already carved, so the
/// free cells are connected.
struct CorridorsConfig {
  IntRange corridor_width{1, 3};
  IntRange corridor_count{4, 10};
  IntRange corridor_length{6, 24};
};

/// Fills `map` (any size >= 3x3; every cell is overwritten).
void buildRooms(GridMap& map, const RoomsConfig& config, Rng& rng);
void buildMaze(GridMap& map, const MazeConfig& config, Rng& rng);
void buildCorridors(GridMap& map, const CorridorsConfig& config, Rng& rng);

}  // namespace qplan::plugins

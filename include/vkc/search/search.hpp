/// @file
/// @brief Umbrella header of the search module: generic A*, occupancy grids, path post-processing, IV-B arena.
#pragma once

#include "vkc/search/arena.hpp"
#include "vkc/search/astar.hpp"
#include "vkc/search/occupancy_grid.hpp"
#include "vkc/search/path.hpp"
#include "vkc/search/shapes2d.hpp"

/// @file
/// @brief Everything of the collision module: scene, allowed-collision matrix, gradients, swept checks.
#pragma once

#include "vkc/collision/acm_generation.hpp"
#include "vkc/collision/allowed_collision_matrix.hpp"
#include "vkc/collision/collision_scene.hpp"
#include "vkc/collision/distance_gradient.hpp"
#include "vkc/collision/swept.hpp"

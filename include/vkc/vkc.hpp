/// @file
/// @brief Umbrella header: includes every public header of vkc.
///
/// Include this for convenience; include the individual headers (`vkc/<module>/<concept>.hpp`) to keep
/// compile times down. tests/core/test_umbrella.cpp checks that every public header is listed here.
#pragma once

// core/
#include "vkc/core/exceptions.hpp"
#include "vkc/core/se3.hpp"
// model/
#include "vkc/model/data.hpp"
#include "vkc/model/geometry.hpp"
#include "vkc/model/model.hpp"
// kinematics/
#include "vkc/kinematics/forward_kinematics.hpp"
#include "vkc/kinematics/jacobian.hpp"

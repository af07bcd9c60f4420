/// @file
/// @brief All VKC graph operations: reroot, virtual base, scene state, attach/detach, chain, pictures.
///
/// @note Sec. III-A of the paper (VKC construction, Fig. 2).
#pragma once

#include "vkc/graph/attach.hpp"
#include "vkc/graph/chain.hpp"
#include "vkc/graph/dot.hpp"
#include "vkc/graph/reroot.hpp"
#include "vkc/graph/virtual_base.hpp"
#include "vkc/graph/vkc_state.hpp"

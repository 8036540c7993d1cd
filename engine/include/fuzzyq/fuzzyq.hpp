// SPDX-License-Identifier: MIT
#pragma once

// Everything of libfuzzyq's public API in one include.
#include "fuzzyq/action_grid.hpp"
#include "fuzzyq/atomic_file.hpp"
#include "fuzzyq/compiled_model.hpp"
#include "fuzzyq/evaluation.hpp"
#include "fuzzyq/model.hpp"
#include "fuzzyq/navigation.hpp"
#include "fuzzyq/navigation_problem.hpp"
#include "fuzzyq/npy.hpp"
#include "fuzzyq/partition.hpp"
#include "fuzzyq/policy.hpp"
#include "fuzzyq/problem.hpp"
#include "fuzzyq/problem_registry.hpp"
#include "fuzzyq/product_partition.hpp"
#include "fuzzyq/simulation.hpp"
#include "fuzzyq/solver.hpp"
#include "fuzzyq/solver_options.hpp"
#include "fuzzyq/stencil_table.hpp"
#include "fuzzyq/transition_compiler.hpp"
#include "fuzzyq/transition_table.hpp"
#include "fuzzyq/version.hpp"

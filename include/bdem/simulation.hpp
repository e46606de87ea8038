#pragma once
// Simulation<Model>, the time loop: include/bdem/engine/simulation.hpp
// (its parts: engine/, its force-pass executors: parallel/; docs/ENGINE.md).
#include <bdem/engine/simulation.hpp>

// Feature macros for code that must also build against older engines
// (benchmarks comparing against a baseline).
#define BDEM_SIMULATION_HAS_REORDER 1
#define BDEM_SIMULATION_HAS_PHASE_TIMES 1
#define BDEM_SIMULATION_HAS_VECTOR_WIDTH 1
#define BDEM_SIMULATION_HAS_REBALANCE 1
#define BDEM_SIMULATION_HAS_DEAD_BOND_ROWS 1  // stored_bonds(), BondStore::dead

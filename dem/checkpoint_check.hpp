#pragma once
// Consistency of an engine checkpoint before Simulation::restore trusts it: every array has
// the size the layout of dem/checkpoint.cpp implies, every index (contact-set,
// wall-contact, crack and measurement-circle ball indices, wall indices) lies inside the
// particles or walls it refers to, enumerations hold known values, and the state that sizes
// the neighbour search (positions, radii, time step) is finite and positive where it must be.
// A checkpoint that passes cannot make restore or the next step read out of bounds or loop
// on a non-finite grid. Corruption of a value within its range is the checksum's job
// (io/h5_archive.hpp).
#include "dem/archive.hpp"

namespace creepdem::dem {

// Throws InputError listing every violation ("checkpoint: pairs/i[12] = 9000 outside the 94
// particles").
void check_archive_indices(const Archive& a);

}  // namespace creepdem::dem

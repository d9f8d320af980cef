#pragma once
// The membrane (Laplace's equation) on a grid of cells: what the relief's displacement map and the
// cross sketch's blend into the head solve.

#include <vector>

namespace headclone {

/// The membrane on an nx by ny grid: 4 u - (sum of the four neighbours) = 0 at every cell whose
/// `index` is 0 (unknown), the cells marked -2 fixed at their `value`, those marked -1 (and
/// beyond the grid) 0. Writes the unknowns' values (and their indices among the unknowns into
/// `index`); false when the solve fails.
bool SolveMembrane(int nx, int ny, std::vector<int>* index, std::vector<double>* value);

}  // namespace headclone

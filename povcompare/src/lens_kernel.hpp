// The blur kernel of a libdof lens as it appears in the image: the one place
// where the lens's aperture (dof_lens: disk, square or polygon, rotation in
// the lens plane with y up) becomes a Kernel (kernel.hpp: image coordinates,
// y down, unit size).
#pragma once

#include "kernel.hpp"

#include "dof.h"

namespace pc {

// The kernel of a point on `side` of the plane of focus (-1 in front, +1
// behind, 0 on it, which images as behind).  Behind focus the aperture keeps
// its orientation and only image y flips: lens (x, y) -> image (x, -y).  In
// front the rays have crossed, a point reflection: lens (x, y) -> image
// (-x, y).  A disk is Kernel::disk(); a square has its corners at
// (+-1, +-1) turned by lens.rotation; a polygon its lens.blades vertices on
// the unit circle at lens.rotation + 2 pi k / blades (no vertex, an invalid
// kernel, for fewer than 3 blades).
Kernel imaged_kernel(const dof_lens &lens, int side);

} // namespace pc

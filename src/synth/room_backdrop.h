#pragma once
// A studio render's plain backdrop replaced by a room, for the photo path's tests and benchmarks:
// a wall with a vertical gradient, a bright window, shelves and boxes of many colours in the
// outer fifths of the photo, clear of the head (things that touch the head's outline are a case
// the segmentation does not yet handle: a box beside the ear is taken for the person).

#include <vector>

#include "core/image.h"

namespace headclone {

/// `photo`'s pixels within 0.02 of its top-left (backdrop) colour become the room; the same
/// `seed` gives the same room. `truth` receives the subject's own mask (row-major, 1: subject).
Image InARoom(const Image& photo, unsigned seed, std::vector<char>* truth);

}  // namespace headclone

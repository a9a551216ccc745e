#pragma once
// What stops a run at a contact (physics/force_kernel.hpp): the overlap fault.
namespace drumdem {

// The first contact, in one evaluation, whose overlap went beyond the allowed fraction of the
// smaller radius, or whose centres coincided. partner = -1 is the drum wall.
struct ContactFault {
  int grain = -1;
  int partner = -1;
  double gap = 0;     // m
  double radius = 0;  // the smaller radius, m
};

}  // namespace drumdem

#pragma once
// The largest overlap a run reached, as a fraction of the smaller radius, with where and when:
// what tells a user how close a run came to the overlap fault (contact.overlap_fault_fraction).
// The kernel records overlaps from half the fault fraction up (a branch rarely taken), so a run
// that never got there reports none.
namespace drumdem {

struct OverlapRecord {
  double fraction = 0;  // overlap / smaller radius; 0: none above the watch threshold
  int grain = -1;
  int partner = -1;  // -1: the drum wall
  double time = 0;   // s, of the evaluation that saw it
};

}  // namespace drumdem

// make_rank_group of a build without MPI (MULTINAV_MPI=OFF or no MPI found): always one process.
#include "coordination/studies/rank_group.hpp"

namespace multinav {

std::unique_ptr<RankGroup> make_rank_group() {
  return local_rank_group();
}

bool built_with_mpi() {
  return false;
}

}  // namespace multinav

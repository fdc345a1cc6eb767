// SPDX-License-Identifier: MIT
// Open MPI for --mpi: rank and size, MPI_Finalize on scope exit, and an all-ranks AND.
#pragma once

#include <string>

#include "ltsg/common/errors.hpp"

#ifdef LTSG_HAVE_MPI
#include <mpi.h>
#endif

namespace ltsg::apps {

/// Under --mpi the ranks are the shards: an explicit --shard beside it is refused, not ignored.
inline void CheckNoShardWithMpi(bool mpi, bool shard_given, const std::string& shard) {
  if (mpi && shard_given)
    throw InputError("--shard", shard,
                     "cannot be combined with --mpi: under mpirun the ranks are the shards");
}

class MpiSession {
 public:
  /// Initializes MPI when `enabled`; throws InputError naming --mpi if built without it.
  explicit MpiSession(bool enabled) : active_(enabled) {
    if (!enabled) return;
#ifdef LTSG_HAVE_MPI
    MPI_Init(nullptr, nullptr);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
#else
    throw InputError("--mpi", "",
                     "this ltsg was built without Open MPI (install libopenmpi-dev and rebuild)");
#endif
  }
  ~MpiSession() {
#ifdef LTSG_HAVE_MPI
    if (active_) MPI_Finalize();
#endif
  }
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;

  bool active() const { return active_; }
  int rank() const { return rank_; }
  int size() const { return size_; }
  /// True on every rank iff `ok` is true on every rank (a barrier).
  bool AllTrue(bool ok) const {
#ifdef LTSG_HAVE_MPI
    if (active_) {
      int local = ok ? 1 : 0, all = 0;
      MPI_Allreduce(&local, &all, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
      return all != 0;
    }
#endif
    return ok;
  }

 private:
  bool active_;
  int rank_ = 0;
  int size_ = 1;
};

}  // namespace ltsg::apps
